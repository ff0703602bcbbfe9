// Model file reader: TOML -> validated ModelSpec. See ModelFile.h for the format.
#include "kneesim/ModelFile.h"

#include "TomlFields.h"

#include <cstdint>
#include <cstdlib>
#include <filesystem>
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

void readJoints(const FieldTable& top, ModelSpec& spec) {
    for (const FieldTable& raw : top.tableArray("joints")) {
        JointSpec j;
        j.name = raw.reqString("name");
        FieldTable t = raw.renamed("joints." + j.name);
        t.allowOnly({"name", "type", "parent", "child", "location_in_parent_m",
                     "default_translation_m", "default_coordinate_m", "path_file", "axis",
                     "default_rotations_deg", "coordinate_names", "coupling_file", "note"});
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
            if (!fs::exists(j.couplingFile))
                t.fail("coupling_file", "file '" + j.couplingFile + "' does not exist");
        } else if (j.type == "patellofemoral_path") {
            j.defaultPathCoordinate_m = t.reqNumber("default_coordinate_m");
            j.pathFile = resolvePath(t.file(), t.reqString("path_file"));
            if (!fs::exists(j.pathFile))
                t.fail("path_file", "file '" + j.pathFile + "' does not exist");
        } else {
            t.fail("type", "unknown joint type '" + j.type +
                               "' (expected weld, bushing_312, gimbal_312, pin, tibiofemoral_6dof, "
                               "kinematic_tibiofemoral or patellofemoral_path)");
        }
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

void readLigamentFields(const FieldTable& t, LigamentSpec& l) {
    if (auto v = t.optNumber("stiffness_N")) {
        if (*v < 0) t.fail("stiffness_N", "expected a non-negative stiffness (N per unit strain), got " + FieldTable::fmt(*v));
        l.stiffness_N = *v;
    }
    if (auto v = t.optNumber("reference_strain")) {
        if (*v <= -1) t.fail("reference_strain", "expected a strain greater than -1");
        l.referenceStrain = *v;
    }
    if (auto v = t.optNumber("transition_strain")) {
        if (!(*v > 0)) t.fail("transition_strain", "expected a positive transition strain (eps1)");
        l.transitionStrain = *v;
    }
    if (auto v = t.optNumber("damping_Ns_per_m")) {
        if (*v < 0) t.fail("damping_Ns_per_m", "expected a non-negative damping coefficient");
        l.damping_Ns_per_m = *v;
    }
    if (auto v = t.optString("wrap")) l.wrapSphere = *v;
}

void readLigaments(const FieldTable& top, ModelSpec& spec) {
    double eps1 = 0.03, damping = 10;
    if (auto d = top.optTable("ligament_defaults")) {
        d->allowOnly({"transition_strain", "damping_Ns_per_m"});
        eps1 = d->number("transition_strain", eps1);
        damping = d->number("damping_Ns_per_m", damping);
        if (!(eps1 > 0)) d->fail("transition_strain", "expected a positive transition strain");
        if (damping < 0) d->fail("damping_Ns_per_m", "expected a non-negative damping coefficient");
    }
    for (const FieldTable& raw : top.tableArray("ligaments")) {
        LigamentSpec l;
        l.name = raw.reqString("name");
        FieldTable t = raw.renamed("ligaments." + l.name);
        t.allowOnly({"name", "origin", "insertion", "stiffness_N", "reference_strain",
                     "transition_strain", "damping_Ns_per_m", "wrap", "note"});
        l.origin = readBodyPoint(t.reqTable("origin"));
        l.insertion = readBodyPoint(t.reqTable("insertion"));
        l.transitionStrain = eps1;
        l.damping_Ns_per_m = damping;
        if (!t.has("stiffness_N")) t.fail("stiffness_N", "missing required field (a number, N per unit strain)");
        if (!t.has("reference_strain")) t.fail("reference_strain", "missing required field (a number)");
        readLigamentFields(t, l);
        if (spec.findLigament(l.name)) t.fail("name", "duplicate ligament name '" + l.name + "'");
        spec.ligaments.push_back(l);
    }
}

void readContact(const FieldTable& top, ModelSpec& spec) {
    auto c = top.optTable("contact");
    if (!c) return;
    c->allowOnly({"mesh_file", "mesh_body", "plane_body", "mesh_translation_m",
                  "mesh_rotation_xyz_deg", "mesh_scale_to_m", "youngs_modulus_Pa",
                  "poisson_ratio", "combined_thickness_m", "planes", "note"});
    ContactSpec& s = spec.contact;
    s.present = true;
    s.meshFile = resolvePath(c->file(), c->reqString("mesh_file"));
    if (!fs::exists(s.meshFile))
        c->fail("mesh_file", "mesh file '" + s.meshFile + "' does not exist");
    s.meshBody = c->reqString("mesh_body");
    s.planeBody = c->reqString("plane_body");
    s.meshTranslation_m = c->optVec3("mesh_translation_m").value_or(SimTK::Vec3(0));
    s.meshRotationXYZ_deg = c->optVec3("mesh_rotation_xyz_deg").value_or(SimTK::Vec3(0));
    s.meshScaleToMetres = c->number("mesh_scale_to_m", 1.0);
    if (!(s.meshScaleToMetres > 0)) c->fail("mesh_scale_to_m", "expected a positive scale");
    s.youngsModulus_Pa = c->reqPositive("youngs_modulus_Pa");
    s.poissonRatio = c->reqNumber("poisson_ratio");
    if (!(s.poissonRatio >= 0 && s.poissonRatio < 0.5))
        c->fail("poisson_ratio", "expected a Poisson's ratio in [0, 0.5)");
    s.combinedThickness_m = c->reqPositive("combined_thickness_m");
    for (const FieldTable& raw : c->tableArray("planes")) {
        ContactPlaneSpec p;
        p.name = raw.reqString("name");
        FieldTable t = raw.renamed("contact.planes." + p.name);
        t.allowOnly({"name", "origin_m", "normal", "anterior_axis", "half_length_ap_m",
                     "half_length_ml_m", "max_depth_m", "edge_band_m", "onset_depth_m", "note"});
        p.origin_m = t.reqVec3("origin_m");
        p.normal = t.reqVec3("normal");
        if (p.normal.norm() < 1e-9) t.fail("normal", "expected a non-zero vector");
        p.anteriorAxis = t.optVec3("anterior_axis").value_or(SimTK::Vec3(1, 0, 0));
        if (p.anteriorAxis.norm() < 1e-9) t.fail("anterior_axis", "expected a non-zero vector");
        if ((p.anteriorAxis % p.normal).norm() < 1e-6 * p.anteriorAxis.norm() * p.normal.norm())
            t.fail("anterior_axis", "expected an axis not parallel to the normal");
        p.halfLengthAP_m = t.reqPositive("half_length_ap_m");
        p.halfLengthML_m = t.reqPositive("half_length_ml_m");
        p.maxDepth_m = t.number("max_depth_m", p.maxDepth_m);
        if (!(p.maxDepth_m > 0)) t.fail("max_depth_m", "expected a positive depth");
        p.edgeBand_m = t.number("edge_band_m", 0.0);
        p.onsetDepth_m = t.number("onset_depth_m", 0.0);
        if (p.onsetDepth_m < 0 || p.onsetDepth_m >= p.maxDepth_m)
            t.fail("onset_depth_m", "expected a depth in [0, max_depth_m)");
        if (p.edgeBand_m < 0 || p.edgeBand_m >= std::min(p.halfLengthAP_m, p.halfLengthML_m))
            t.fail("edge_band_m", "expected a band in [0, the smaller half length)");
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
        if (!(w.quadrant.empty() || w.quadrant == "+x" || w.quadrant == "-x" ||
              w.quadrant == "+y" || w.quadrant == "-y"))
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

void readMuscles(const FieldTable& top, ModelSpec& spec) {
    for (const FieldTable& raw : top.tableArray("muscles")) {
        MuscleSpec m;
        m.name = raw.reqString("name");
        FieldTable t = raw.renamed("muscles." + m.name);
        t.allowOnly({"name", "max_isometric_force_N", "optimal_fiber_length_m",
                     "tendon_slack_length_m", "pennation_deg", "passive_strain_at_one_norm_force",
                     "passive_shape", "active_shape", "tendon_strain_at_one_norm_force",
                     "activation_time_constant_s", "deactivation_time_constant_s",
                     "max_contraction_velocity_opt_per_s", "max_lengthening_force",
                     "force_velocity_shape", "minimum_activation", "default_activation",
                     "path", "wraps", "note"});
        m.maxIsometricForce_N = t.reqPositive("max_isometric_force_N");
        m.optimalFiberLength_m = t.reqPositive("optimal_fiber_length_m");
        m.tendonSlackLength_m = t.reqPositive("tendon_slack_length_m");
        m.pennationAtOptimal_deg = t.reqNonNegative("pennation_deg");
        if (m.pennationAtOptimal_deg >= 90) t.fail("pennation_deg", "expected an angle below 90 deg");
        m.passiveStrainAtOneNormForce = t.number("passive_strain_at_one_norm_force", m.passiveStrainAtOneNormForce);
        m.passiveShape = t.number("passive_shape", m.passiveShape);
        m.activeShape = t.number("active_shape", m.activeShape);
        m.tendonStrainAtOneNormForce = t.number("tendon_strain_at_one_norm_force", m.tendonStrainAtOneNormForce);
        m.activationTimeConstant_s = t.number("activation_time_constant_s", m.activationTimeConstant_s);
        m.deactivationTimeConstant_s = t.number("deactivation_time_constant_s", m.deactivationTimeConstant_s);
        m.maxContractionVelocity_optPerS = t.number("max_contraction_velocity_opt_per_s", m.maxContractionVelocity_optPerS);
        m.maxLengtheningForce = t.number("max_lengthening_force", m.maxLengtheningForce);
        m.forceVelocityShape = t.number("force_velocity_shape", m.forceVelocityShape);
        m.minimumActivation = t.number("minimum_activation", m.minimumActivation);
        m.defaultActivation = t.number("default_activation", m.minimumActivation);
        for (const char* k : {"passive_strain_at_one_norm_force", "passive_shape", "active_shape",
                              "tendon_strain_at_one_norm_force", "activation_time_constant_s",
                              "deactivation_time_constant_s", "max_contraction_velocity_opt_per_s",
                              "force_velocity_shape"})
            if (t.has(k) && !(*t.optNumber(k) > 0)) t.fail(k, "expected a positive number");
        if (!(m.maxLengtheningForce > 1)) t.fail("max_lengthening_force", "expected a number above 1");
        if (!(m.minimumActivation >= 0 && m.minimumActivation < 1))
            t.fail("minimum_activation", "expected a value in [0, 1)");
        if (!(m.defaultActivation >= m.minimumActivation && m.defaultActivation <= 1))
            t.fail("default_activation", "expected a value in [minimum_activation, 1]");
        for (const FieldTable& p : t.tableArray("path")) m.path.push_back(readBodyPoint(p));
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
            if (ws.fromPoint < 0 || ws.fromPoint >= n) w.fail("from_point", "expected a path point index in [0, " + std::to_string(n - 1) + "]");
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
            if (!bodyKnown(*b)) fail(j.sourceFile, "joints." + j.name, "unknown body '" + *b + "' (bodies: " + bodyList + ")");
        if (j.child == "ground") fail(j.sourceFile, "joints." + j.name + ".child", "ground cannot be a child");
        if (!children.insert(j.child).second)
            fail(j.sourceFile, "joints." + j.name + ".child", "body '" + j.child + "' already has a joint to its parent");
    }
    for (const auto& b : spec.bodies)
        if (!children.count(b.name)) fail(f, "bodies." + b.name, "body has no joint connecting it to the model");
    for (const auto& w : spec.wrapSpheres)
        if (!bodyKnown(w.body)) fail(f, "wrap_spheres." + w.name + ".body", "unknown body '" + w.body + "' (bodies: " + bodyList + ")");
    for (const auto& l : spec.ligaments) {
        if (!bodyKnown(l.origin.body)) fail(f, "ligaments." + l.name + ".origin.body", "unknown body '" + l.origin.body + "' (bodies: " + bodyList + ")");
        if (!bodyKnown(l.insertion.body)) fail(f, "ligaments." + l.name + ".insertion.body", "unknown body '" + l.insertion.body + "' (bodies: " + bodyList + ")");
        if (l.origin.body == l.insertion.body) fail(f, "ligaments." + l.name, "origin and insertion are on the same body");
        if (!l.wrapSphere.empty()) {
            const WrapSphereSpec* w = nullptr;
            for (const auto& s : spec.wrapSpheres) if (s.name == l.wrapSphere) w = &s;
            if (!w) fail(f, "ligaments." + l.name + ".wrap", "unknown wrap sphere '" + l.wrapSphere + "'");
            if (w->body != l.origin.body && w->body != l.insertion.body)
                fail(f, "ligaments." + l.name + ".wrap", "the wrap sphere must be fixed on the origin or insertion body");
        }
    }
    if (spec.contact.present) {
        if (!bodyKnown(spec.contact.meshBody)) fail(f, "contact.mesh_body", "unknown body '" + spec.contact.meshBody + "'");
        if (!bodyKnown(spec.contact.planeBody)) fail(f, "contact.plane_body", "unknown body '" + spec.contact.planeBody + "'");
    }
    for (const auto& w : spec.wrapCylinders)
        if (!bodyKnown(w.body)) fail(f, "wrap_cylinders." + w.name + ".body", "unknown body '" + w.body + "'");
    for (const auto& w : spec.wrapEllipsoids)
        if (!bodyKnown(w.body)) fail(f, "wrap_ellipsoids." + w.name + ".body", "unknown body '" + w.body + "'");
    for (const auto& m : spec.muscles) {
        for (size_t i = 0; i < m.path.size(); ++i)
            if (!bodyKnown(m.path[i].body))
                fail(f, "muscles." + m.name + ".path[" + std::to_string(i) + "].body", "unknown body '" + m.path[i].body + "'");
        for (const auto& w : m.wraps) {
            bool found = false;
            for (const auto& c : spec.wrapCylinders) found |= c.name == w.surface;
            for (const auto& e : spec.wrapEllipsoids) found |= e.name == w.surface;
            if (!found) fail(f, "muscles." + m.name + ".wraps", "unknown wrap surface '" + w.surface + "'");
        }
    }
}

ModelSpec loadRecursive(const std::string& path, int depth) {
    if (depth > 8) throw InputError(path, "base", "too many nested base files (a cycle?)");
    if (!fs::exists(path)) throw InputError(path, "", "model file does not exist");
    toml::table root;
    try {
        root = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        throw InputError(path, "line " + std::to_string(e.source().begin.line),
                         "not valid TOML: " + std::string(e.description()));
    }
    FieldTable top(root, path, "");
    ModelSpec spec;
    if (auto base = top.optString("base")) {
        top.allowOnly({"base", "name", "remove_ligaments", "remove_all_ligaments", "remove_contact",
                       "ligament_overrides", "joint_overrides", "note"});
        spec = loadRecursive(resolvePath(path, *base), depth + 1);
        if (auto n = top.optString("name")) spec.name = *n;
        for (const std::string& b : top.optStringList("remove_ligaments")) {
            if (!spec.findLigament(b))
                top.fail("remove_ligaments", "unknown ligament bundle '" + b + "'");
            removeLigament(spec, b, path);
        }
        if (top.has("remove_all_ligaments")) {
            const toml::node* n = top.raw().get("remove_all_ligaments");
            if (!n->is_boolean()) top.fail("remove_all_ligaments", "expected true or false");
            if (*n->value<bool>()) spec.ligaments.clear();
        }
        if (top.has("remove_contact")) {
            const toml::node* n = top.raw().get("remove_contact");
            if (!n->is_boolean()) top.fail("remove_contact", "expected true or false");
            if (*n->value<bool>()) spec.contact = ContactSpec();
        }
        if (auto jo = top.optTable("joint_overrides")) {
            // Replace a joint's type (e.g. the 6-dof knee by the kinematic knee).
            for (auto&& [k, node] : jo->raw()) {
                std::string name(k.str());
                JointSpec* j = nullptr;
                for (auto& x : spec.joints) if (x.name == name) j = &x;
                if (!j) jo->fail(name, "unknown joint '" + name + "'");
                if (!node.is_table()) jo->fail(name, "expected a table of fields");
                FieldTable t(*node.as_table(), path, "joint_overrides." + name);
                t.allowOnly({"type", "coupling_file"});
                j->type = t.reqString("type");
                j->sourceFile = path;
                if (j->type == "kinematic_tibiofemoral") {
                    j->couplingFile = resolvePath(path, t.reqString("coupling_file"));
                    if (!fs::exists(j->couplingFile))
                        t.fail("coupling_file", "file '" + j->couplingFile + "' does not exist");
                } else if (j->type != "tibiofemoral_6dof") {
                    t.fail("type", "a knee can be overridden as tibiofemoral_6dof or kinematic_tibiofemoral");
                }
            }
        }
        if (auto ov = top.optTable("ligament_overrides")) {
            for (auto&& [k, node] : ov->raw()) {
                std::string bundle(k.str());
                LigamentSpec* l = spec.findLigament(bundle);
                if (!l) ov->fail(bundle, "unknown ligament bundle '" + bundle + "'");
                if (!node.is_table()) ov->fail(bundle, "expected a table of fields");
                FieldTable t(*node.as_table(), path, "ligament_overrides." + bundle);
                t.allowOnly({"stiffness_N", "reference_strain", "transition_strain", "damping_Ns_per_m", "wrap"});
                readLigamentFields(t, *l);
            }
        }
        return spec;
    }
    top.allowOnly({"name", "gravity_m_per_s2", "bodies", "joints", "wrap_spheres",
                   "ligament_defaults", "ligaments", "contact", "wrap_cylinders",
                   "wrap_ellipsoids", "muscles", "note"});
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

void setLigamentParameter(ModelSpec& spec, const std::string& bundle, const std::string& field,
                          double value, const std::string& origin) {
    LigamentSpec* l = spec.findLigament(bundle);
    if (!l) {
        std::string names;
        for (const auto& x : spec.ligaments) names += (names.empty() ? "" : ", ") + x.name;
        throw InputError(origin, bundle + "." + field, "unknown ligament bundle '" + bundle + "' (bundles: " + names + ")");
    }
    auto bad = [&](const std::string& what) {
        throw InputError(origin, bundle + "." + field, what + ", got " + detail::FieldTable::fmt(value));
    };
    if (!std::isfinite(value)) bad("expected a finite number");
    if (field == "stiffness" || field == "stiffness_N") {
        if (value < 0) bad("expected a non-negative stiffness (N per unit strain)");
        l->stiffness_N = value;
    } else if (field == "reference_strain") {
        if (value <= -1) bad("expected a strain greater than -1");
        l->referenceStrain = value;
    } else if (field == "transition_strain") {
        if (!(value > 0)) bad("expected a positive transition strain");
        l->transitionStrain = value;
    } else if (field == "damping" || field == "damping_Ns_per_m") {
        if (value < 0) bad("expected a non-negative damping coefficient (N s/m)");
        l->damping_Ns_per_m = value;
    } else {
        throw InputError(origin, bundle + "." + field,
                         "unknown ligament field '" + field +
                             "' (expected stiffness, reference_strain, transition_strain or damping)");
    }
}

void removeLigament(ModelSpec& spec, const std::string& bundle, const std::string& origin) {
    for (auto it = spec.ligaments.begin(); it != spec.ligaments.end(); ++it)
        if (it->name == bundle) { spec.ligaments.erase(it); return; }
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
