#include "kneesim/ModelOverride.h"
#include "kneesim/DecimalNumber.h"

#include "kneesim/InputError.h"
#include "kneesim/ModelFile.h"

#include "ModelChangesJson.h"

#include <cmath>
#include <cstdlib>
#include <fstream>

namespace kneesim {

ModelOverride parseModelOverride(const std::string& s, const std::string& origin) {
    const size_t dot = s.find('.'), eq = s.find('=');
    if (dot == std::string::npos || eq == std::string::npos || eq < dot || dot == 0)
        throw InputError(origin, s, "expected BUNDLE.FIELD=VALUE, BUNDLE.FIELD+=VALUE or BUNDLE.FIELD*=VALUE");
    ModelOverride o;
    o.text = s;
    o.bundle = s.substr(0, dot);
    size_t fieldEnd = eq;
    if (eq > dot + 1 && (s[eq - 1] == '+' || s[eq - 1] == '*')) {
        o.operation = s[eq - 1] == '+' ? ModelOverride::Operation::Add : ModelOverride::Operation::Scale;
        fieldEnd = eq - 1;
    }
    o.field = s.substr(dot + 1, fieldEnd - dot - 1);
    if (o.field.empty()) throw InputError(origin, s, "the field name is empty (expected BUNDLE.FIELD=VALUE)");
    const std::string value = s.substr(eq + 1);
    const DecimalNumber v = parseDecimal(value);
    o.value = v.value;
    if (!v.ok() || !std::isfinite(o.value))
        throw InputError(origin, s, "the value '" + value + "' is not a finite decimal number");
    return o;
}

namespace {

// The model file's value of a field, under the names setLigamentParameter takes.
double currentValue(const LigamentSpec& l, const ModelOverride& o, const std::string& origin) {
    const LigamentParams& p = l.params;
    if (o.field == "stiffness" || o.field == "stiffness_N") return p.stiffness_N;
    if (o.field == "reference_strain") return p.referenceStrain;
    if (o.field == "toe_region_strain") return p.toeRegionStrain();
    if (o.field == "damping" || o.field == "damping_Ns_per_m") return p.damping_Ns_per_m;
    throw InputError(origin, o.text,
                     "unknown ligament field '" + o.field +
                         "' (expected stiffness, reference_strain, toe_region_strain or damping)");
}

}  // namespace

void applyModelOverrides(ModelSpec& spec, const std::vector<ModelOverride>& overrides, const std::string& origin) {
    for (const ModelOverride& o : overrides) {
        double v = o.value;
        if (o.operation != ModelOverride::Operation::Set) {
            const LigamentSpec* l = spec.findLigament(o.bundle);
            if (!l) {
                std::string names;
                for (const LigamentSpec& x : spec.ligaments) names += (names.empty() ? "" : ", ") + x.name;
                throw InputError(origin, o.text, "unknown ligament bundle '" + o.bundle + "' (bundles: " + names + ")");
            }
            const double now = currentValue(*l, o, origin);
            v = o.operation == ModelOverride::Operation::Add ? now + o.value : now * o.value;
        }
        setLigamentParameter(spec, o.bundle, o.field, v, origin + ": " + o.text);
    }
}

std::vector<std::string> ModelChanges::notes() const {
    std::vector<std::string> n;
    for (const std::string& b : removedBundles) n.push_back("removed " + b);
    for (const ModelOverride& o : overrides) n.push_back("set " + o.text);
    return n;
}

std::vector<std::string> ModelChanges::arguments() const {
    std::vector<std::string> a;
    for (const std::string& b : removedBundles) a.insert(a.end(), {"--remove", b});
    for (const ModelOverride& o : overrides) a.insert(a.end(), {"--set", o.text});
    return a;
}

ModelChanges parseModelChanges(const std::vector<std::string>& sets, const std::vector<std::string>& removes,
                               const std::string& setOrigin, const std::string& removeOrigin) {
    ModelChanges c;
    for (const std::string& b : removes) {
        if (b.empty()) throw InputError(removeOrigin, "", "a bundle name is empty (expected e.g. aACL,pACL)");
        c.removedBundles.push_back(b);
    }
    for (const std::string& s : sets) c.overrides.push_back(parseModelOverride(s, setOrigin));
    return c;
}

void applyModelChanges(ModelSpec& spec, const ModelChanges& changes, const std::string& origin) {
    for (const std::string& b : changes.removedBundles) removeLigament(spec, b, origin);
    applyModelOverrides(spec, changes.overrides, origin);
}

ModelChanges readRecordedModelChanges(const std::string& summaryJsonPath) {
    std::ifstream in(summaryJsonPath);
    if (!in) throw InputError(summaryJsonPath, "", "cannot be read");
    const nlohmann::json js = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (js.is_discarded() || !js.is_object()) throw InputError(summaryJsonPath, "", "not a JSON object");
    return detail::modelChangesFromJson(js, summaryJsonPath);
}

ModelSpec loadChangedModel(const std::string& file, const std::shared_ptr<const ModelSpec>& inMemory,
                           const ModelChanges& changes, const std::string& origin) {
    ModelSpec spec = inMemory ? *inMemory : loadModelSpec(file);
    applyModelChanges(spec, changes, origin);
    return spec;
}

}  // namespace kneesim
