#include "kneesim/ModelVariantFile.h"

#include "kneesim/InputError.h"
#include "kneesim/ModelFile.h"
#include "kneesim/StoTable.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

namespace kneesim {

namespace fs = std::filesystem;

namespace {

std::string number(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

// A TOML basic string (paths and names: escape backslash and quote).
std::string quoted(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
        if (c == '\\' || c == '"') q += '\\';
        q += c;
    }
    return q + "\"";
}

// The first way `a` and `b` differ in what a variant file can carry or is
// checked for, or "" when they agree.
std::string firstDifference(const ModelSpec& a, const ModelSpec& b) {
    if (a.ligaments.size() != b.ligaments.size())
        return std::to_string(a.ligaments.size()) + " ligament bundles, read back " +
               std::to_string(b.ligaments.size());
    for (const LigamentSpec& l : a.ligaments) {
        const LigamentSpec* r = b.findLigament(l.name);
        if (!r) return "ligament bundle '" + l.name + "' is not in the file read back";
        const LigamentParams &p = l.params, &q = r->params;
        if (p.stiffness_N != q.stiffness_N || p.referenceStrain != q.referenceStrain ||
            p.transitionStrain_eps1 != q.transitionStrain_eps1 || p.damping_Ns_per_m != q.damping_Ns_per_m)
            return "ligament bundle '" + l.name + "' parameters differ when read back";
        if (l.wrapSphere != r->wrapSphere) return "ligament bundle '" + l.name + "' wraps differently";
    }
    if (a.bodies.size() != b.bodies.size()) return "the bodies differ from the base file's";
    if (a.joints.size() != b.joints.size()) return "the joints differ from the base file's";
    for (size_t i = 0; i < a.joints.size(); ++i)
        if (a.joints[i].name != b.joints[i].name || a.joints[i].type != b.joints[i].type)
            return "joint '" + a.joints[i].name + "' differs from the base file's";
    if (a.muscles.size() != b.muscles.size()) return "the muscles differ from the base file's";
    if (a.contact.present != b.contact.present || a.contact.planes.size() != b.contact.planes.size())
        return "the contact differs from the base file's";
    return "";
}

}  // namespace

std::string modelVariantText(const ModelSpec& spec) {
    if (spec.sourceFile.empty() || !fs::exists(spec.sourceFile))
        throw InputError(spec.sourceFile, "", "the model has no file it was read from to write a variant of");
    const ModelSpec base = loadModelSpec(spec.sourceFile);
    std::ostringstream t;
    t << "# A variant of " << fs::path(spec.sourceFile).filename().string()
      << " written by kneesim (ModelVariantFile.h):\n# the ligament changes made to it in memory.\n";
    t << "base = " << quoted(fs::absolute(spec.sourceFile).lexically_normal().string()) << "\n";
    t << "name = " << quoted(spec.name) << "\n";
    std::string removed;
    for (const LigamentSpec& l : base.ligaments)
        if (!spec.findLigament(l.name)) removed += (removed.empty() ? "" : ", ") + quoted(l.name);
    if (!removed.empty()) t << "remove_ligaments = [" << removed << "]\n";
    for (const LigamentSpec& l : spec.ligaments) {
        const LigamentSpec* b = base.findLigament(l.name);
        if (!b) throw InputError(spec.sourceFile, "ligaments." + l.name, "a bundle the base file does not have");
        const LigamentParams &p = l.params, &q = b->params;
        std::ostringstream fields;
        if (p.stiffness_N != q.stiffness_N) fields << "stiffness_N = " << number(p.stiffness_N) << "\n";
        if (p.referenceStrain != q.referenceStrain)
            fields << "reference_strain = " << number(p.referenceStrain) << "\n";
        if (p.transitionStrain_eps1 != q.transitionStrain_eps1)
            fields << "toe_region_strain = " << number(p.toeRegionStrain()) << "\n";
        if (p.damping_Ns_per_m != q.damping_Ns_per_m)
            fields << "damping_Ns_per_m = " << number(p.damping_Ns_per_m) << "\n";
        if (!fields.str().empty()) t << "\n[ligament_overrides." << quoted(l.name) << "]\n" << fields.str();
    }
    return t.str();
}

void writeModelVariant(const ModelSpec& spec, const std::string& path) {
    const std::string text = modelVariantText(spec);
    writeTextFileAtomically(path, text);
    const std::string diff = firstDifference(spec, loadModelSpec(path));
    if (!diff.empty()) {
        std::error_code ec;
        fs::remove(path, ec);  // no file that would rebuild another model
        throw InputError(path, "",
                         "the written variant does not reproduce the model in memory (" + diff +
                             "): only ligament changes can be written as a variant");
    }
}

}  // namespace kneesim
