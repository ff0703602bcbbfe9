#include "kneesim/StudyLoadFile.h"

#include "kneesim/detail/TomlFields.h"

#include <filesystem>

namespace kneesim {

using detail::FieldTable;

namespace {
constexpr double kRadPerDeg = M_PI / 180;

std::string bodyName(const FieldTable& t, const std::string& key, const std::vector<std::string>& known) {
    const std::string name = t.reqString(key);
    if (known.empty()) return name;
    for (const std::string& k : known)
        if (k == name) return name;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    t.fail(key, "no body named '" + name + "' in the model (bodies: " + list + ")");
}

RelativeAngleSpec readAngle(const FieldTable& owner) {
    const FieldTable t = owner.reqTable("angle");
    t.allowOnly({"axis", "zero_direction", "measured_direction", "note"});
    RelativeAngleSpec a;
    a.axis_A = t.reqVec3("axis");
    a.zeroDirection_A = t.reqVec3("zero_direction");
    a.measuredDirection_B = t.reqVec3("measured_direction");
    a.validate(t.file(), t.path() + ".");
    return a;
}

bool optBool(const FieldTable& t, const std::string& key, bool dflt) {
    const toml::node* n = t.raw().get(key);
    if (!n) return dflt;
    if (!n->is_boolean()) t.fail(key, "expected true or false");
    return *n->value<bool>();
}

template <class Each>
void forEachTable(const FieldTable& top, const std::string& key, Each each) {
    const auto group = top.optTable(key);
    if (!group) return;
    for (auto&& [name, node] : group->raw()) {
        const std::string n(name.str());
        if (!node.is_table()) group->fail(n, "expected a table [" + key + "." + n + "]");
        each(n, FieldTable(*node.as_table(), top.file(), key + "." + n));
    }
}
}  // namespace

const NamedLinearLoad* StudyLoads::findLinearForce(const std::string& name) const {
    for (const auto& l : linearForces)
        if (l.name == name) return &l;
    return nullptr;
}
const NamedTorsionSpring* StudyLoads::findTorsionSpring(const std::string& name) const {
    for (const auto& s : torsionSprings)
        if (s.name == name) return &s;
    return nullptr;
}

StudyLoads readStudyLoads(const std::string& path, const std::vector<std::string>& knownBodies) {
    if (!std::filesystem::is_regular_file(path)) throw InputError(path, "", "no such file (a study load TOML file)");
    const toml::table root = detail::parseTomlFile(path);
    const FieldTable top(root, path, "");
    top.allowOnly({"linear_force", "torsion_spring", "note"});
    StudyLoads loads;
    forEachTable(top, "linear_force", [&](const std::string& name, const FieldTable& t) {
        t.allowOnly({"reference_body", "loaded_body", "station_m", "direction", "force0_N", "angle0_deg",
                     "stiffness_N_per_deg", "clamp_at_zero", "angle", "note"});
        NamedLinearLoad l;
        l.name = name;
        l.referenceBody = bodyName(t, "reference_body", knownBodies);
        l.loadedBody = bodyName(t, "loaded_body", knownBodies);
        l.params.angle = readAngle(t);
        l.params.station_B_m = t.reqVec3("station_m");
        l.params.direction_B = t.reqVec3("direction");
        if (l.params.direction_B.norm() == 0) t.fail("direction", "expected a non-zero direction");
        l.params.force0_N = t.reqNumber("force0_N");
        l.params.angle0_rad = t.reqNumber("angle0_deg") * kRadPerDeg;
        l.params.stiffness_N_per_rad = t.reqNumber("stiffness_N_per_deg") / kRadPerDeg;
        l.params.clampAtZero = optBool(t, "clamp_at_zero", false);
        l.params.validate(path, t.path() + ".");
        loads.linearForces.push_back(l);
    });
    forEachTable(top, "torsion_spring", [&](const std::string& name, const FieldTable& t) {
        t.allowOnly({"reference_body", "loaded_body", "stiffness_Nm_per_deg", "neutral_angle_deg", "angle", "note"});
        NamedTorsionSpring s;
        s.name = name;
        s.referenceBody = bodyName(t, "reference_body", knownBodies);
        s.loadedBody = bodyName(t, "loaded_body", knownBodies);
        s.params.angle = readAngle(t);
        s.params.stiffness_Nm_per_rad = t.reqNonNegative("stiffness_Nm_per_deg") / kRadPerDeg;
        s.params.neutralAngle_rad = t.reqNumber("neutral_angle_deg") * kRadPerDeg;
        s.params.validate(path, t.path() + ".");
        loads.torsionSprings.push_back(s);
    });
    return loads;
}

}  // namespace kneesim
