// Model: a model file (knee.toml, lower_limb*.toml) read into a ModelSpec with
// the programs' overrides (--remove BUNDLE, --set BUNDLE.FIELD=VALUE / += / *=),
// its ligament parameters read and set by bundle name, and the Simbody model
// it builds (KneeModel), with each bundle's length, strain and tension at a
// configuration given by coordinate name.
#include "Bindings.h"

#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/ModelFile.h"
#include "kneesim/ModelOverride.h"
#include "kneesim/ModelVariantFile.h"
#include "kneesim/Version.h"

#include <pybind11/stl.h>

#include <map>
#include <memory>

namespace kneesim::python {

namespace {

const LigamentSpec& ligamentOf(const ModelSpec& spec, const std::string& bundle) {
    if (const LigamentSpec* l = spec.findLigament(bundle)) return *l;
    std::string names;
    for (const auto& x : spec.ligaments) names += (names.empty() ? "" : ", ") + x.name;
    throw InputError(spec.sourceFile, "ligaments." + bundle,
                     "unknown ligament bundle '" + bundle + "' (bundles: " + names + ")");
}

py::dict ligamentDict(const LigamentSpec& l) {
    py::dict d;
    d["stiffness"] = l.params.stiffness_N;  // N per unit strain
    d["reference_strain"] = l.params.referenceStrain;
    d["toe_region_strain"] = l.params.toeRegionStrain();  // eps_t = 2 eps1
    d["transition_strain_eps1"] = l.params.transitionStrain_eps1;
    d["damping"] = l.params.damping_Ns_per_m;  // N s/m
    d["origin_body"] = l.origin.body;
    d["insertion_body"] = l.insertion.body;
    d["wrap_sphere"] = l.wrapSphere;
    return d;
}

// Remove, then change: the programs' --remove and --set (ModelOverride.h).
ModelSpec loadWithOverrides(const std::string& path, const std::vector<std::string>& sets,
                            const std::vector<std::string>& removes) {
    return loadChangedModel(path, nullptr, modelChangesOf(sets, removes), "load_model");
}

// Each bundle's length (m), slack length (m), strain and tension (N) at the
// model's reference state with the named coordinates (rad or m, the user's
// convention: knee_flexion positive in flexion) changed and zero speeds.
py::dict ligamentStates(const KneeModel& model, const std::map<std::string, double>& coordinates) {
    const LigamentSet* ligs = model.ligaments();
    if (!ligs) throw InputError(model.spec().sourceFile, "ligaments", "the model has no ligament bundles");
    SimTK::State s = model.initialState();
    for (const auto& [name, value] : coordinates) {
        const KneeModel::Coordinate& c = model.findCoordinate(name);
        s.updQ()[model.qIndex(s, c)] = c.sign * finiteArgument("coordinates." + name, value);
    }
    s.updU() = 0;
    model.system().realize(s, SimTK::Stage::Velocity);
    py::dict out;
    for (int i = 0; i < ligs->getNumBundles(); ++i) {
        py::dict d;
        d["length_m"] = ligs->getLength(s, i);
        d["slack_length_m"] = ligs->getSlackLength(i);
        d["strain"] = ligs->getStrain(s, i);
        d["tension_N"] = ligs->getTension(s, i);
        out[py::str(ligs->getBundle(i).name)] = d;
    }
    return out;
}

}  // namespace

void bindModel(py::module_& m) {
    m.def("version", &version, "kneesim's version");
    m.def("default_model_directory", &defaultModelDirectory,
          "the built-in models: $KNEESIM_MODEL_DIR, else the source tree's models/, else the installed copy");

    py::class_<ModelSpec>(m, "ModelSpec",
                          "A model file's validated data (ModelSpec.h). Change its ligaments here, then pass it "
                          "as model= to any run_* (the run uses this object, and writes it into its results "
                          "folder as model.toml), build it with build_model(), or save it with write().")
        .def_readonly("name", &ModelSpec::name)
        .def_readonly("source_file", &ModelSpec::sourceFile)
        .def_property_readonly("ligament_names",
                               [](const ModelSpec& s) {
                                   std::vector<std::string> n;
                                   for (const auto& l : s.ligaments) n.push_back(l.name);
                                   return n;
                               })
        .def_property_readonly("muscle_names",
                               [](const ModelSpec& s) {
                                   std::vector<std::string> n;
                                   for (const auto& x : s.muscles) n.push_back(x.params.name);
                                   return n;
                               })
        .def_property_readonly("body_names",
                               [](const ModelSpec& s) {
                                   std::vector<std::string> n;
                                   for (const auto& b : s.bodies) n.push_back(b.name);
                                   return n;
                               })
        .def(
            "ligament", [](const ModelSpec& s, const std::string& b) { return ligamentDict(ligamentOf(s, b)); },
            py::arg("bundle"),
            "A bundle's parameters: stiffness (N/strain), reference_strain, toe_region_strain (eps_t = 2 eps1), "
            "transition_strain_eps1, damping (N s/m), bodies, wrap sphere. InputError for an unknown bundle.")
        .def(
            "set_ligament",
            [](ModelSpec& s, const std::string& bundle, const std::string& field, double value) {
                setLigamentParameter(s, bundle, field, value, "set_ligament");
            },
            py::arg("bundle"), py::arg("field"), py::arg("value"),
            "Set stiffness, reference_strain, toe_region_strain or damping of a bundle (as --set does); InputError "
            "for an unknown bundle or field or a value out of bounds.")
        .def(
            "apply",
            [](ModelSpec& s, const std::string& text) {
                applyModelOverrides(s, {parseModelOverride(text, "apply")}, "apply");
            },
            py::arg("override"), "Apply 'BUNDLE.FIELD=VALUE', '+=VALUE' or '*=VALUE' (ModelOverride.h).")
        .def(
            "remove_ligament", [](ModelSpec& s, const std::string& b) { removeLigament(s, b, "remove_ligament"); },
            py::arg("bundle"))
        .def("copy", [](const ModelSpec& s) { return ModelSpec(s); })
        .def(
            "write", [](const ModelSpec& s, const std::string& path) { writeModelVariant(s, path); }, py::arg("path"),
            "Write the model as a model file: a variant of source_file with the ligament changes made since "
            "(remove_ligaments, [ligament_overrides]), read back and checked (ModelVariantFile.h).")
        .def("__repr__", [](const ModelSpec& s) {
            return "<kneesim.ModelSpec '" + s.name + "' from " + s.sourceFile + ": " + std::to_string(s.bodies.size()) +
                   " bodies, " + std::to_string(s.ligaments.size()) + " ligament bundles, " +
                   std::to_string(s.muscles.size()) + " muscles>";
        });

    m.def(
        "load_model",
        [](const std::string& path, const std::vector<std::string>& set, const std::vector<std::string>& remove) {
            return loadWithOverrides(path, set, remove);
        },
        py::arg("path"), py::arg("set") = std::vector<std::string>{}, py::arg("remove") = std::vector<std::string>{},
        "Read a model file (and its base chain); `remove` bundles, then apply `set` overrides "
        "('BUNDLE.FIELD=VALUE', '+=', '*='), as the programs' --remove and --set do.");

    py::class_<KneeModel, std::unique_ptr<KneeModel>>(m, "KneeModel",
                                                      "The Simbody system a ModelSpec describes (KneeModel.h).")
        .def(py::init([](const ModelSpec& spec) {
                 py::gil_scoped_release nogil;
                 return std::make_unique<KneeModel>(spec);
             }),
             py::arg("spec"))
        .def_property_readonly("name", [](const KneeModel& k) { return k.spec().name; })
        .def_property_readonly("spec", [](const KneeModel& k) { return k.spec(); })
        .def_property_readonly("femur_body", &KneeModel::femurBodyName)
        .def_property_readonly("tibia_body", &KneeModel::tibiaBodyName)
        .def_property_readonly("patella_body", &KneeModel::patellaBodyName)
        .def_property_readonly("has_6dof_knee", &KneeModel::hasTibiofemoralJoint)
        .def_property_readonly("has_kinematic_knee", &KneeModel::hasKinematicKnee)
        .def_property_readonly("num_muscles", &KneeModel::getNumMuscles)
        .def_property_readonly("coordinate_names",
                               [](const KneeModel& k) {
                                   std::vector<std::string> n;
                                   for (const auto& c : k.coordinates()) n.push_back(c.name);
                                   return n;
                               })
        .def_property_readonly("bundle_names",
                               [](const KneeModel& k) {
                                   std::vector<std::string> n;
                                   if (const LigamentSet* l = k.ligaments())
                                       for (int i = 0; i < l->getNumBundles(); ++i) n.push_back(l->getBundle(i).name);
                                   return n;
                               })
        .def("ligament_states", &ligamentStates, py::arg("coordinates") = std::map<std::string, double>{},
             "Each bundle's length_m, slack_length_m, strain and tension_N at the reference state with the named "
             "coordinates set (rad or m; knee_flexion positive in flexion) and zero speeds.");

    m.def(
        "build_model",
        [](const ModelSpec& spec) {
            py::gil_scoped_release nogil;
            return std::make_unique<KneeModel>(spec);
        },
        py::arg("spec"), "Build the model (a KneeModel).");
}

}  // namespace kneesim::python
