#pragma once
// Private helper of the studies' writers and readers: ModelChanges as the
// "model_changes" entry of a summary.json, {"remove": [names], "set": [texts]}.
#include "kneesim/InputError.h"
#include "kneesim/ModelOverride.h"
#include "kneesim/Report.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace kneesim::detail {

/// The changes in a Report: a "Model changed" line each in Markdown, and
/// "model_changes" {"remove", "set"} in JSON (what readRecordedModelChanges reads).
inline void addModelChanges(Report& report, const ModelChanges& c) {
    for (const std::string& n : c.notes()) report.fact("", "Model changed", n);
    std::vector<std::string> sets;
    for (const ModelOverride& o : c.overrides) sets.push_back(o.text);
    report.value("model_changes.remove", c.removedBundles);
    report.value("model_changes.set", sets);
}

/// The summary's "model_changes" (none when absent); InputError naming `file`.
inline ModelChanges modelChangesFromJson(const nlohmann::json& summary, const std::string& file) {
    if (!summary.contains("model_changes")) return {};
    const nlohmann::json& j = summary["model_changes"];
    auto names = [&](const char* key) {
        std::vector<std::string> out;
        if (!j.is_object() || !j.contains(key)) return out;
        if (!j[key].is_array())
            throw InputError(file, std::string("model_changes.") + key, "expected a list of strings");
        for (const nlohmann::json& x : j[key]) {
            if (!x.is_string())
                throw InputError(file, std::string("model_changes.") + key, "expected a list of strings");
            out.push_back(x.get<std::string>());
        }
        return out;
    };
    if (!j.is_object()) throw InputError(file, "model_changes", "expected {\"remove\": [...], \"set\": [...]}");
    return parseModelChanges(names("set"), names("remove"), file + ": model_changes.set",
                             file + ": model_changes.remove");
}

}  // namespace kneesim::detail
