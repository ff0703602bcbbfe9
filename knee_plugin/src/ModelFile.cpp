// Model file reader: TOML -> validated ModelSpec. See ModelFile.h for the format.
#include "kneesim/ModelFile.h"

#include "kneesim/detail/TomlFields.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>

namespace fs = std::filesystem;

namespace kneesim {
namespace {

using detail::FieldTable;

std::string resolvePath(const std::string& file, const std::string& relative) {
    fs::path p(relative);
    if (p.is_absolute()) return p.string();
    return (fs::path(file).parent_path() / p).lexically_normal().string();
}

BodyPointSpec readBodyPoint(const FieldTable& t) {
    t.allowOnly({"body", "point_m"});
    BodyPointSpec bp;
    bp.body = t.reqString("body");
    bp.point_m = t.reqVec3("point_m");
    return bp;
}

void readBodies(const FieldTable& top, ModelSpec& spec) {
    for (const FieldTable& raw : top.tableArray("bodies")) {
        BodySpec b;
        b.name = raw.reqString("name");
        FieldTable t = raw.renamed("bodies." + b.name);
        t.allowOnly({"name", "mass_kg", "mass_center_m", "inertia_kg_m2", "note"});
        b.mass_kg = t.reqPositive("mass_kg");
        b.massCenter_m = t.reqVec3("mass_center_m");
        b.principalInertia_kg_m2 = t.reqVec3("inertia_kg_m2");
        for (int i = 0; i < 3; ++i)
            if (!(b.principalInertia_kg_m2[i] > 0))
                t.fail("inertia_kg_m2", "expected three positive principal moments");
        if (b.name == "ground") t.fail("name", "'ground' is reserved for the inertial frame");
        if (spec.findBody(b.name)) t.fail("name", "duplicate body name '" + b.name + "'");
        spec.bodies.push_back(b);
    }
}

// range_deg = { knee_flexion = [0, 120] } and range_m = { knee_tx = [-0.02, 0.02] }:
// per named coordinate, [lower, upper] in degrees (rotations) or metres
// (translations); stored in rad or m. KneeModel checks the names and kinds.
void readCoordinateRanges(const FieldTable& t, JointSpec& j) {
    for (const char* key : {"range_deg", "range_m"}) {
        auto ranges = t.optTable(key);
        if (!ranges) continue;
        const double toSI = std::string(key) == "range_deg" ? SimTK::Pi / 180 : 1.0;
        for (auto&& [k, node] : ranges->raw()) {
            const std::string name(k.str());
            const toml::array* a = node.as_array();
            SimTK::Vec2 r;
            bool ok = a && a->size() == 2;
            for (int i = 0; ok && i < 2; ++i) {
                const toml::node& e = *a->get(i);
                ok = (e.is_floating_point() || e.is_integer()) && std::isfinite(*e.value<double>());
                if (ok) r[i] = *e.value<double>() * toSI;
            }
            if (!ok) ranges->fail(name, "expected [lower, upper]: two finite numbers");
            if (!(r[0] < r[1])) ranges->fail(name, "expected lower < upper");
            j.coordinateRanges.push_back({name, r, toSI != 1.0, ranges->where(name)});
        }
    }
}

// The 6-dof knee's secondary-coordinate damping (JointSpec): read onto a
// tibiofemoral_6dof joint, refused on any other type (a joint file's or a
// variant's joint_overrides).
const char* const kTranslationDampingKey = "secondary_translation_damping_Ns_per_m";
const char* const kRotationDampingKey = "secondary_rotation_damping_Nms_per_rad";

void readSecondaryDamping(const FieldTable& t, JointSpec& j) {
    for (const char* key : {kTranslationDampingKey, kRotationDampingKey})
        if (t.has(key) && j.type != "tibiofemoral_6dof")
            t.fail(key,
                   "a " + j.type + " joint has no secondary coordinates to damp: only a tibiofemoral_6dof joint has");
    if (t.has(kTranslationDampingKey))
        j.secondaryTranslationDamping_Ns_per_m = t.reqNonNegative(kTranslationDampingKey);
    if (t.has(kRotationDampingKey)) j.secondaryRotationDamping_Nms_per_rad = t.reqNonNegative(kRotationDampingKey);
}

void readJoints(const FieldTable& top, ModelSpec& spec) {
    for (const FieldTable& raw : top.tableArray("joints")) {
        JointSpec j;
        j.name = raw.reqString("name");
        FieldTable t = raw.renamed("joints." + j.name);
        t.allowOnly({"name", "type", "parent", "child", "location_in_parent_m", "default_translation_m",
                     "default_coordinate_m", "path_file", "axis", "default_rotations_deg", "coordinate_names",
                     "coupling_file", "patellar_tendon", "range_deg", "range_m", "note", kTranslationDampingKey,
                     kRotationDampingKey});
        j.type = t.reqString("type");
        j.parent = t.reqString("parent");
        j.child = t.reqString("child");
        j.sourceFile = t.file();
        j.locationInParent_m = t.optVec3("location_in_parent_m").value_or(SimTK::Vec3(0));
        j.coordinateNames = t.optStringList("coordinate_names");
        auto expectNames = [&](size_t n) {
            if (!j.coordinateNames.empty() && j.coordinateNames.size() != n)
                t.fail("coordinate_names", "expected " + std::to_string(n) + " names for a " + j.type + " joint");
        };
        if (j.type == "weld") {
            expectNames(0);
        } else if (j.type == "bushing_312" || j.type == "gimbal_312") {
            expectNames(j.type == "bushing_312" ? 6 : 3);
            j.defaultRotations_deg = t.optVec3("default_rotations_deg").value_or(SimTK::Vec3(0));
            if (j.type == "bushing_312")
                j.defaultTranslation_m = t.optVec3("default_translation_m").value_or(SimTK::Vec3(0));
        } else if (j.type == "pin") {
            expectNames(1);
            j.axis = t.reqVec3("axis");
            if (j.axis.norm() < 1e-9) t.fail("axis", "expected a non-zero axis");
        } else if (j.type == "tibiofemoral_6dof") {
            j.defaultTranslation_m = t.reqVec3("default_translation_m");
        } else if (j.type == "kinematic_tibiofemoral") {
            j.couplingFile = resolvePath(t.file(), t.reqString("coupling_file"));
            if (!fs::exists(j.couplingFile)) t.fail("coupling_file", "file '" + j.couplingFile + "' does not exist");
        } else if (j.type == "patellofemoral_path") {
            j.defaultPathCoordinate_m = t.reqNumber("default_coordinate_m");
            j.pathFile = resolvePath(t.file(), t.reqString("path_file"));
            if (!fs::exists(j.pathFile)) t.fail("path_file", "file '" + j.pathFile + "' does not exist");
            j.patellarTendon = t.optStringList("patellar_tendon");
        } else {
            t.fail("type", "unknown joint type '" + j.type +
                               "' (expected weld, bushing_312, gimbal_312, pin, tibiofemoral_6dof, "
                               "kinematic_tibiofemoral or patellofemoral_path)");
        }
        readSecondaryDamping(t, j);
        if (t.has("patellar_tendon") && j.type != "patellofemoral_path")
            t.fail("patellar_tendon", "only a patellofemoral_path joint names the patellar tendon bundles");
        readCoordinateRanges(t, j);
        spec.joints.push_back(j);
    }
}

void readWrapSpheres(const FieldTable& top, ModelSpec& spec) {
    for (const FieldTable& raw : top.tableArray("wrap_spheres")) {
        WrapSphereSpec w;
        w.name = raw.reqString("name");
        FieldTable t = raw.renamed("wrap_spheres." + w.name);
        t.allowOnly({"name", "body", "center_m", "radius_m", "note"});
        w.body = t.reqString("body");
        w.center_m = t.reqVec3("center_m");
        w.radius_m = t.reqPositive("radius_m");
        spec.wrapSpheres.push_back(w);
    }
}

// Why: the seed's eps1 is half of OpenSim's Blankevoort1991Ligament
// transition_strain (the end of the toe region, eps_t = 2 eps1). A key of that
// name would mean one thing here and the other there, so it is refused and the
// toe region is given as toe_region_strain = eps_t, OpenSim's value as is.
[[noreturn]] void refuseTransitionStrain(const FieldTable& t) {
    const double v = t.reqNumber("transition_strain");
    t.fail("transition_strain",
           "this key is ambiguous and no longer read: the seed's transition strain eps1 (toe region 0 .. 2 eps1) "
           "is half of OpenSim's Blankevoort1991Ligament transition_strain (toe region 0 .. eps_t). Write "
           "toe_region_strain = eps_t instead: OpenSim's transition_strain as is, or 2 x the seed's eps1 (here " +
               FieldTable::fmt(v) + " as eps1 would be toe_region_strain = " + FieldTable::fmt(2 * v) +
               "; the seed's eps1 = 0.03 is 0.06)");
}

// The Blankevoort parameters a table may set (a bundle, its override, the
// defaults); bounds from LigamentParams::check(), reported at the key's line.
void readLigamentParams(const FieldTable& t, LigamentParams& p) {
    if (t.has("transition_strain")) refuseTransitionStrain(t);
    p.stiffness_N = t.number("stiffness_N", p.stiffness_N);
    p.referenceStrain = t.number("reference_strain", p.referenceStrain);
    if (auto v = t.optNumber("toe_region_strain")) p.setToeRegionStrain(*v);
    p.damping_Ns_per_m = t.number("damping_Ns_per_m", p.damping_Ns_per_m);
    if (const ParameterCheck problem = p.check()) t.fail(problem->key, problem->problem);
}

void readLigamentFields(const FieldTable& t, LigamentSpec& l) {
    readLigamentParams(t, l.params);
    if (auto v = t.optString("wrap")) l.wrapSphere = *v;
}

void readLigaments(const FieldTable& top, ModelSpec& spec) {
    LigamentParams defaults;  // the seed's eps1 and c unless [ligament_defaults] says otherwise
    if (auto d = top.optTable("ligament_defaults")) {
        d->allowOnly({"transition_strain", "toe_region_strain", "damping_Ns_per_m"});
        readLigamentParams(*d, defaults);
    }
    for (const FieldTable& raw : top.tableArray("ligaments")) {
        LigamentSpec l;
        l.name = raw.reqString("name");
        FieldTable t = raw.renamed("ligaments." + l.name);
        t.allowOnly({"name", "origin", "insertion", "stiffness_N", "reference_strain", "transition_strain",
                     "toe_region_strain", "damping_Ns_per_m", "wrap", "note"});
        l.origin = readBodyPoint(t.reqTable("origin"));
        l.insertion = readBodyPoint(t.reqTable("insertion"));
        l.params = defaults;
        if (!t.has("stiffness_N")) t.fail("stiffness_N", "missing required field (a number, N per unit strain)");
        if (!t.has("reference_strain")) t.fail("reference_strain", "missing required field (a number)");
        readLigamentFields(t, l);
        if (spec.findLigament(l.name)) t.fail("name", "duplicate ligament name '" + l.name + "'");
        spec.ligaments.push_back(l);
    }
}

// One bounded contact plane ([[contact.planes]] of a model file, or
// [[add_contact_planes]] of a variant file); `prefix` names its table in errors.
ContactPlane readContactPlane(const FieldTable& raw, const std::string& prefix) {
    ContactPlane p;
    p.name = raw.reqString("name");
    FieldTable t = raw.renamed(prefix + p.name);
    t.allowOnly({"name", "origin_m", "normal", "anterior_axis", "half_length_ap_m", "half_length_ml_m", "max_depth_m",
                 "edge_band_m", "onset_depth_m", "note"});
    p.origin_T = t.reqVec3("origin_m");
    const SimTK::Vec3 normal = t.reqVec3("normal");
    if (normal.norm() < 1e-9) t.fail("normal", "expected a non-zero vector");
    p.normal_T = SimTK::UnitVec3(normal);
    const SimTK::Vec3 anterior = t.optVec3("anterior_axis").value_or(SimTK::Vec3(1, 0, 0));
    if (anterior.norm() < 1e-9) t.fail("anterior_axis", "expected a non-zero vector");
    p.axis1_T = SimTK::UnitVec3(anterior);
    p.halfLength1_m = t.reqNumber("half_length_ap_m");
    p.halfLength2_m = t.reqNumber("half_length_ml_m");
    p.maxDepth_m = t.number("max_depth_m", p.maxDepth_m);
    p.edgeBand_m = t.number("edge_band_m", p.edgeBand_m);
    p.onsetDepth_m = t.number("onset_depth_m", p.onsetDepth_m);
    if (const ParameterCheck problem = p.check()) t.fail(problem->key, problem->problem);
    return p;
}

void readContact(const FieldTable& top, ModelSpec& spec) {
    auto c = top.optTable("contact");
    if (!c) return;
    c->allowOnly({"mesh_file", "mesh_body", "plane_body", "mesh_translation_m", "mesh_rotation_xyz_deg",
                  "mesh_scale_to_m", "youngs_modulus_Pa", "poisson_ratio", "combined_thickness_m", "planes", "note"});
    ContactSpec& s = spec.contact;
    s.present = true;
    s.meshFile = resolvePath(c->file(), c->reqString("mesh_file"));
    if (!fs::exists(s.meshFile)) c->fail("mesh_file", "mesh file '" + s.meshFile + "' does not exist");
    s.meshBody = c->reqString("mesh_body");
    s.planeBody = c->reqString("plane_body");
    s.meshTranslation_m = c->optVec3("mesh_translation_m").value_or(SimTK::Vec3(0));
    s.meshRotationXYZ_deg = c->optVec3("mesh_rotation_xyz_deg").value_or(SimTK::Vec3(0));
    s.meshScaleToMetres = c->number("mesh_scale_to_m", 1.0);
    if (!(s.meshScaleToMetres > 0)) c->fail("mesh_scale_to_m", "expected a positive scale");
    s.foundation.youngsModulus_Pa = c->reqNumber("youngs_modulus_Pa");
    s.foundation.poissonRatio = c->reqNumber("poisson_ratio");
    s.foundation.combinedThickness_m = c->reqNumber("combined_thickness_m");
    if (const ParameterCheck problem = s.foundation.check()) c->fail(problem->key, problem->problem);
    for (const FieldTable& raw : c->tableArray("planes")) {
        ContactPlane p = readContactPlane(raw, "contact.planes.");
        if (s.findPlane(p.name)) raw.fail("name", "duplicate contact plane name '" + p.name + "'");
        s.planes.push_back(p);
    }
    if (s.planes.empty()) c->fail("planes", "expected at least one [[contact.planes]] block");
}

void readWrapCylinders(const FieldTable& top, ModelSpec& spec) {
    for (const FieldTable& raw : top.tableArray("wrap_cylinders")) {
        WrapCylinderSpec w;
        w.name = raw.reqString("name");
        FieldTable t = raw.renamed("wrap_cylinders." + w.name);
        t.allowOnly({"name", "body", "rotation_xyz_deg", "translation_m", "radius_m", "quadrant", "note"});
        w.body = t.reqString("body");
        w.rotationXYZ_deg = t.optVec3("rotation_xyz_deg").value_or(SimTK::Vec3(0));
        w.translation_m = t.reqVec3("translation_m");
        w.radius_m = t.reqPositive("radius_m");
        w.quadrant = t.optString("quadrant").value_or("");
        if (!(w.quadrant.empty() || w.quadrant == "+x" || w.quadrant == "-x" || w.quadrant == "+y" ||
              w.quadrant == "-y"))
            t.fail("quadrant", "expected one of \"+x\", \"-x\", \"+y\", \"-y\" (or omit it)");
        spec.wrapCylinders.push_back(w);
    }
}

void readWrapEllipsoids(const FieldTable& top, ModelSpec& spec) {
    for (const FieldTable& raw : top.tableArray("wrap_ellipsoids")) {
        WrapEllipsoidSpec w;
        w.name = raw.reqString("name");
        FieldTable t = raw.renamed("wrap_ellipsoids." + w.name);
        t.allowOnly({"name", "body", "rotation_xyz_deg", "translation_m", "radii_m", "note"});
        w.body = t.reqString("body");
        w.rotationXYZ_deg = t.optVec3("rotation_xyz_deg").value_or(SimTK::Vec3(0));
        w.translation_m = t.reqVec3("translation_m");
        w.radii_m = t.reqVec3("radii_m");
        for (int i = 0; i < 3; ++i)
            if (!(w.radii_m[i] > 0)) t.fail("radii_m", "expected three positive radii");
        spec.wrapEllipsoids.push_back(w);
    }
}

// The Appendix B constants a [[muscles]] block or [muscle_defaults] may set.
// default_activation falls back to `defaultActivation` if given (from
// [muscle_defaults]), else to the muscle's minimum_activation.
void readMuscleConstants(const FieldTable& t, ThelenMuscleParams& p, std::optional<double> defaultActivation) {
    p.passiveStrainAtOneNormForce = t.number("passive_strain_at_one_norm_force", p.passiveStrainAtOneNormForce);
    p.passiveShape = t.number("passive_shape", p.passiveShape);
    p.activeShape = t.number("active_shape", p.activeShape);
    p.tendonStrainAtOneNormForce = t.number("tendon_strain_at_one_norm_force", p.tendonStrainAtOneNormForce);
    p.activationTimeConstant_s = t.number("activation_time_constant_s", p.activationTimeConstant_s);
    p.deactivationTimeConstant_s = t.number("deactivation_time_constant_s", p.deactivationTimeConstant_s);
    p.maxContractionVelocity_optPerS = t.number("max_contraction_velocity_opt_per_s", p.maxContractionVelocity_optPerS);
    p.maxLengtheningForce = t.number("max_lengthening_force", p.maxLengtheningForce);
    p.forceVelocityShape = t.number("force_velocity_shape", p.forceVelocityShape);
    p.minimumActivation = t.number("minimum_activation", p.minimumActivation);
    p.defaultActivation = t.number("default_activation", defaultActivation.value_or(p.minimumActivation));
}

void readMuscles(const FieldTable& top, ModelSpec& spec) {
    ThelenMuscleParams defaults;
    std::optional<double> defaultActivation;
    if (auto d = top.optTable("muscle_defaults")) {
        d->allowOnly({"passive_strain_at_one_norm_force", "passive_shape", "active_shape",
                      "tendon_strain_at_one_norm_force", "activation_time_constant_s", "deactivation_time_constant_s",
                      "max_contraction_velocity_opt_per_s", "max_lengthening_force", "force_velocity_shape",
                      "minimum_activation", "default_activation", "note"});
        defaultActivation = d->optNumber("default_activation");
        readMuscleConstants(*d, defaults, defaultActivation);
    }
    for (const FieldTable& raw : top.tableArray("muscles")) {
        MuscleSpec m;
        const std::string name = raw.reqString("name");
        FieldTable t = raw.renamed("muscles." + name);
        t.allowOnly({"name", "max_isometric_force_N", "optimal_fiber_length_m", "tendon_slack_length_m",
                     "pennation_deg", "passive_strain_at_one_norm_force", "passive_shape", "active_shape",
                     "tendon_strain_at_one_norm_force", "activation_time_constant_s", "deactivation_time_constant_s",
                     "max_contraction_velocity_opt_per_s", "max_lengthening_force", "force_velocity_shape",
                     "minimum_activation", "default_activation", "path", "wraps", "note"});
        ThelenMuscleParams& p = m.params;
        p = defaults;  // the seed's constants unless [muscle_defaults] or this table says otherwise
        p.name = name;
        p.maxIsometricForce_N = t.reqNumber("max_isometric_force_N");
        p.optimalFiberLength_m = t.reqNumber("optimal_fiber_length_m");
        p.tendonSlackLength_m = t.reqNumber("tendon_slack_length_m");
        p.pennationAtOptimal_rad = t.reqNumber("pennation_deg") * SimTK::Pi / 180;
        readMuscleConstants(t, p, defaultActivation);
        if (const ParameterCheck problem = p.check()) t.fail(problem->key, problem->problem);
        for (const FieldTable& point : t.tableArray("path")) m.path.push_back(readBodyPoint(point));
        if (m.path.size() < 2) t.fail("path", "expected at least two path points ([[muscles.path]] blocks)");
        for (const FieldTable& w : t.tableArray("wraps")) {
            w.allowOnly({"surface", "from_point", "to_point"});
            MuscleWrapSpec ws;
            ws.surface = w.reqString("surface");
            auto pointIndex = [&](const char* key, int dflt) {
                const toml::node* n = w.raw().get(key);
                if (!n) return dflt;
                if (!n->is_integer()) w.fail(key, "expected a whole path point index");
                int64_t v = *n->value<int64_t>();
                if (v < -1 || v > 10000) w.fail(key, "expected -1 or a path point index");
                return int(v);
            };
            ws.fromPoint = pointIndex("from_point", 0);
            ws.toPoint = pointIndex("to_point", -1);
            int n = int(m.path.size());
            if (ws.fromPoint < 0 || ws.fromPoint >= n)
                w.fail("from_point", "expected a path point index in [0, " + std::to_string(n - 1) + "]");
            if (ws.toPoint != -1 && (ws.toPoint <= ws.fromPoint || ws.toPoint >= n))
                w.fail("to_point", "expected -1 or a path point index after from_point");
            m.wraps.push_back(ws);
        }
        spec.muscles.push_back(m);
    }
}

// Name checks that need the whole model (bodies, surfaces) after all reading.
void crossCheck(const ModelSpec& spec) {
    auto bodyKnown = [&](const std::string& b) { return b == "ground" || spec.findBody(b); };
    auto fail = [&](const std::string& file, const std::string& field, const std::string& msg) {
        throw InputError(file, field, msg);
    };
    const std::string& f = spec.sourceFile;
    std::string bodyList = "ground";
    for (const auto& b : spec.bodies) bodyList += ", " + b.name;
    std::set<std::string> children;
    for (const auto& j : spec.joints) {
        for (const std::string* b : {&j.parent, &j.child})
            if (!bodyKnown(*b))
                fail(j.sourceFile, "joints." + j.name, "unknown body '" + *b + "' (bodies: " + bodyList + ")");
        if (j.child == "ground") fail(j.sourceFile, "joints." + j.name + ".child", "ground cannot be a child");
        if (!children.insert(j.child).second)
            fail(j.sourceFile, "joints." + j.name + ".child",
                 "body '" + j.child + "' already has a joint to its parent");
    }
    for (const auto& b : spec.bodies)
        if (!children.count(b.name)) fail(f, "bodies." + b.name, "body has no joint connecting it to the model");
    for (const auto& w : spec.wrapSpheres)
        if (!bodyKnown(w.body))
            fail(f, "wrap_spheres." + w.name + ".body", "unknown body '" + w.body + "' (bodies: " + bodyList + ")");
    for (const auto& l : spec.ligaments) {
        if (!bodyKnown(l.origin.body))
            fail(f, "ligaments." + l.name + ".origin.body",
                 "unknown body '" + l.origin.body + "' (bodies: " + bodyList + ")");
        if (!bodyKnown(l.insertion.body))
            fail(f, "ligaments." + l.name + ".insertion.body",
                 "unknown body '" + l.insertion.body + "' (bodies: " + bodyList + ")");
        if (l.origin.body == l.insertion.body)
            fail(f, "ligaments." + l.name, "origin and insertion are on the same body");
        if (!l.wrapSphere.empty()) {
            const WrapSphereSpec* w = nullptr;
            for (const auto& s : spec.wrapSpheres)
                if (s.name == l.wrapSphere) w = &s;
            if (!w) fail(f, "ligaments." + l.name + ".wrap", "unknown wrap sphere '" + l.wrapSphere + "'");
            if (w->body != l.origin.body && w->body != l.insertion.body)
                fail(f, "ligaments." + l.name + ".wrap",
                     "the wrap sphere must be fixed on the origin or insertion body");
        }
    }
    for (const auto& j : spec.joints)
        for (const std::string& b : j.patellarTendon) {
            const LigamentSpec* l = spec.findLigament(b);
            if (!l) fail(j.sourceFile, "joints." + j.name + ".patellar_tendon", "unknown ligament bundle '" + b + "'");
            if (l->origin.body != j.child && l->insertion.body != j.child)
                fail(j.sourceFile, "joints." + j.name + ".patellar_tendon",
                     "bundle '" + b + "' is not attached to the patella body '" + j.child + "'");
        }
    if (spec.contact.present) {
        if (!bodyKnown(spec.contact.meshBody))
            fail(f, "contact.mesh_body", "unknown body '" + spec.contact.meshBody + "'");
        if (!bodyKnown(spec.contact.planeBody))
            fail(f, "contact.plane_body", "unknown body '" + spec.contact.planeBody + "'");
    }
    for (const auto& w : spec.wrapCylinders)
        if (!bodyKnown(w.body)) fail(f, "wrap_cylinders." + w.name + ".body", "unknown body '" + w.body + "'");
    for (const auto& w : spec.wrapEllipsoids)
        if (!bodyKnown(w.body)) fail(f, "wrap_ellipsoids." + w.name + ".body", "unknown body '" + w.body + "'");
    for (const auto& m : spec.muscles) {
        for (size_t i = 0; i < m.path.size(); ++i)
            if (!bodyKnown(m.path[i].body))
                fail(f, "muscles." + m.params.name + ".path[" + std::to_string(i) + "].body",
                     "unknown body '" + m.path[i].body + "'");
        for (const auto& w : m.wraps) {
            bool found = false;
            for (const auto& c : spec.wrapCylinders) found |= c.name == w.surface;
            for (const auto& e : spec.wrapEllipsoids) found |= e.name == w.surface;
            if (!found) fail(f, "muscles." + m.params.name + ".wraps", "unknown wrap surface '" + w.surface + "'");
        }
    }
}

ModelSpec loadRecursive(const std::string& path, int depth) {
    if (depth > 8) throw InputError(path, "base", "too many nested base files (a cycle?)");
    if (!fs::exists(path)) throw InputError(path, "", "model file does not exist");
    const toml::table root = detail::parseTomlFile(path);
    FieldTable top(root, path, "");
    ModelSpec spec;
    if (auto base = top.optString("base")) {
        top.allowOnly({"base", "name", "remove_ligaments", "remove_all_ligaments", "remove_contact",
                       "remove_contact_planes", "add_contact_planes", "ligament_overrides", "joint_overrides", "note"});
        spec = loadRecursive(resolvePath(path, *base), depth + 1);
        if (auto n = top.optString("name")) spec.name = *n;
        for (const std::string& b : top.optStringList("remove_ligaments")) {
            if (!spec.findLigament(b)) top.fail("remove_ligaments", "unknown ligament bundle '" + b + "'");
            removeLigament(spec, b, path);
        }
        if (top.has("remove_all_ligaments")) {
            const toml::node* n = top.raw().get("remove_all_ligaments");
            if (!n->is_boolean()) top.fail("remove_all_ligaments", "expected true or false");
            if (*n->value<bool>()) {
                spec.ligaments.clear();
                for (JointSpec& j : spec.joints) j.patellarTendon.clear();
            }
        }
        if (top.has("remove_contact")) {
            const toml::node* n = top.raw().get("remove_contact");
            if (!n->is_boolean()) top.fail("remove_contact", "expected true or false");
            if (*n->value<bool>()) spec.contact = ContactSpec();
        }
        // Contact planes by name: drop some of the base's (e.g. the tibial
        // eminence, for the seed's two plateaus) or add more (same fields as
        // [[contact.planes]]). Removal first, so a variant can replace a plane.
        for (const std::string& name : top.optStringList("remove_contact_planes")) {
            if (!spec.contact.present || !spec.contact.findPlane(name))
                top.fail("remove_contact_planes", "unknown contact plane '" + name + "'");
            auto& v = spec.contact.planes;
            v.erase(std::remove_if(v.begin(), v.end(), [&](const ContactPlane& p) { return p.name == name; }), v.end());
        }
        for (const FieldTable& raw : top.tableArray("add_contact_planes")) {
            ContactPlane p = readContactPlane(raw, "add_contact_planes.");
            if (!spec.contact.present) raw.fail("name", "the base model has no [contact] to add a plane to");
            if (spec.contact.findPlane(p.name)) raw.fail("name", "duplicate contact plane name '" + p.name + "'");
            spec.contact.planes.push_back(p);
        }
        if (spec.contact.present && spec.contact.planes.empty())
            top.fail("remove_contact_planes", "no contact plane left (use remove_contact = true to drop the contact)");
        if (auto jo = top.optTable("joint_overrides")) {
            // Replace a joint's type (e.g. the 6-dof knee by the kinematic knee).
            for (auto&& [k, node] : jo->raw()) {
                std::string name(k.str());
                JointSpec* j = nullptr;
                for (auto& x : spec.joints)
                    if (x.name == name) j = &x;
                if (!j) jo->fail(name, "unknown joint '" + name + "'");
                if (!node.is_table()) jo->fail(name, "expected a table of fields");
                FieldTable t(*node.as_table(), path, "joint_overrides." + name);
                t.allowOnly(
                    {"type", "coupling_file", "range_deg", "range_m", kTranslationDampingKey, kRotationDampingKey});
                j->type = t.reqString("type");
                // Another type has other coordinates: the base's ranges go, the override's apply.
                j->coordinateRanges.clear();
                readCoordinateRanges(t, *j);
                j->sourceFile = path;
                if (j->type == "kinematic_tibiofemoral") {
                    // No secondary coordinates: the base knee's damping goes with them.
                    j->secondaryTranslationDamping_Ns_per_m = 0;
                    j->secondaryRotationDamping_Nms_per_rad = 0;
                    j->couplingFile = resolvePath(path, t.reqString("coupling_file"));
                    if (!fs::exists(j->couplingFile))
                        t.fail("coupling_file", "file '" + j->couplingFile + "' does not exist");
                } else if (j->type != "tibiofemoral_6dof") {
                    t.fail("type", "a knee can be overridden as tibiofemoral_6dof or kinematic_tibiofemoral");
                }
                readSecondaryDamping(t, *j);
            }
        }
        if (auto ov = top.optTable("ligament_overrides")) {
            for (auto&& [k, node] : ov->raw()) {
                std::string bundle(k.str());
                LigamentSpec* l = spec.findLigament(bundle);
                if (!l) ov->fail(bundle, "unknown ligament bundle '" + bundle + "'");
                if (!node.is_table()) ov->fail(bundle, "expected a table of fields");
                FieldTable t(*node.as_table(), path, "ligament_overrides." + bundle);
                t.allowOnly({"stiffness_N", "reference_strain", "transition_strain", "toe_region_strain",
                             "damping_Ns_per_m", "wrap"});
                readLigamentFields(t, *l);
            }
        }
        return spec;
    }
    top.allowOnly({"name", "gravity_m_per_s2", "bodies", "joints", "wrap_spheres", "ligament_defaults", "ligaments",
                   "contact", "wrap_cylinders", "wrap_ellipsoids", "muscle_defaults", "muscles", "note"});
    spec.name = top.optString("name").value_or(fs::path(path).stem().string());
    spec.gravity_m_per_s2 = top.optVec3("gravity_m_per_s2").value_or(SimTK::Vec3(0, -9.80665, 0));
    readBodies(top, spec);
    readJoints(top, spec);
    readWrapSpheres(top, spec);
    readLigaments(top, spec);
    readContact(top, spec);
    readWrapCylinders(top, spec);
    readWrapEllipsoids(top, spec);
    readMuscles(top, spec);
    return spec;
}

}  // namespace

ModelSpec loadModelSpec(const std::string& path) {
    ModelSpec spec = loadRecursive(path, 0);
    spec.sourceFile = path;
    crossCheck(spec);
    return spec;
}

void setLigamentParameter(ModelSpec& spec, const std::string& bundle, const std::string& field, double value,
                          const std::string& origin) {
    LigamentSpec* l = spec.findLigament(bundle);
    if (!l) {
        std::string names;
        for (const auto& x : spec.ligaments) names += (names.empty() ? "" : ", ") + x.name;
        throw InputError(origin, bundle + "." + field,
                         "unknown ligament bundle '" + bundle + "' (bundles: " + names + ")");
    }
    auto bad = [&](const std::string& what) {
        throw InputError(origin, bundle + "." + field, what + ", got " + detail::FieldTable::fmt(value));
    };
    if (!std::isfinite(value)) bad("expected a finite number");
    LigamentParams p = l->params;
    if (field == "stiffness" || field == "stiffness_N") {
        p.stiffness_N = value;
    } else if (field == "reference_strain") {
        p.referenceStrain = value;
    } else if (field == "toe_region_strain") {
        p.setToeRegionStrain(value);
    } else if (field == "damping" || field == "damping_Ns_per_m") {
        p.damping_Ns_per_m = value;
    } else if (field == "transition_strain") {
        bad("'transition_strain' is ambiguous (the seed's eps1 is half of OpenSim's transition_strain): give "
            "toe_region_strain = eps_t = 2 eps1 (OpenSim's transition_strain as is; the seed's is 0.06)");
    } else {
        throw InputError(origin, bundle + "." + field,
                         "unknown ligament field '" + field +
                             "' (expected stiffness, reference_strain, toe_region_strain or damping)");
    }
    if (const ParameterCheck problem = p.check()) bad(problem->problem);
    l->params = p;
}

void removeLigament(ModelSpec& spec, const std::string& bundle, const std::string& origin) {
    for (auto it = spec.ligaments.begin(); it != spec.ligaments.end(); ++it)
        if (it->name == bundle) {
            spec.ligaments.erase(it);
            for (JointSpec& j : spec.joints)  // a removed tendon bundle is no longer part of the tendon
                j.patellarTendon.erase(std::remove(j.patellarTendon.begin(), j.patellarTendon.end(), bundle),
                                       j.patellarTendon.end());
            return;
        }
    std::string names;
    for (const auto& x : spec.ligaments) names += (names.empty() ? "" : ", ") + x.name;
    throw InputError(origin, bundle, "unknown ligament bundle '" + bundle + "' (bundles: " + names + ")");
}

std::string defaultModelDirectory() {
    if (const char* env = std::getenv("KNEESIM_MODEL_DIR")) return env;
#ifdef KNEESIM_SOURCE_MODEL_DIR
    if (fs::exists(KNEESIM_SOURCE_MODEL_DIR)) return KNEESIM_SOURCE_MODEL_DIR;
#endif
    return KNEESIM_INSTALLED_MODEL_DIR;
}

}  // namespace kneesim
