#include "program/ViewFolder.h"

#include "kneesim/InputError.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

namespace kneesim::program {

namespace fs = std::filesystem;

namespace {

std::string findStates(const fs::path& dir) {
    if (fs::is_regular_file(dir / "states.sto")) return (dir / "states.sto").string();
    std::vector<std::string> found;
    std::error_code ec;
    for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        if (it.depth() > 1) it.disable_recursion_pending();
        if (it->is_regular_file() && it->path().filename() == "states.sto") found.push_back(it->path().string());
    }
    std::sort(found.begin(), found.end());
    if (found.size() == 1) return found.front();
    if (found.empty())
        throw InputError(dir.string(), "states.sto",
                         "no states.sto in the folder or its subfolders: replay needs a run that records states "
                         "(kneesim-cmc, kneesim-loading, kneesim-gait), or --states FILE");
    std::string list;
    for (const std::string& f : found) list += "\n  kneesim-view " + fs::path(f).parent_path().string();
    throw InputError(dir.string(), "states.sto", "several runs in this folder; pick one:" + list);
}

std::string findModel(const fs::path& statesFile, std::string& summaryFile) {
    fs::path d = statesFile.parent_path();
    for (int up = 0; up <= 2 && !d.empty(); ++up, d = d.parent_path()) {
        const fs::path summary = d / "summary.json";
        if (!fs::is_regular_file(summary)) continue;
        std::ifstream in(summary);
        const nlohmann::json js = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
        if (js.is_discarded())
            throw InputError(summary.string(), "summary.json", "not valid JSON; give the model with --model");
        if (js.is_object() && js.contains("model") && js["model"].is_string()) {
            summaryFile = summary.string();
            return js["model"].get<std::string>();
        }
    }
    throw InputError(statesFile.parent_path().string(), "summary.json",
                     "no summary.json naming the run's model (key \"model\") here or above; give it with --model");
}

}  // namespace

ViewFolder resolveViewFolder(const std::string& folder, const std::string& modelOption,
                             const std::string& statesOption) {
    ViewFolder v;
    if (!statesOption.empty()) {
        if (!fs::is_regular_file(statesOption)) throw InputError(statesOption, "--states", "no such file");
        v.statesFile = statesOption;
    } else {
        if (!fs::is_directory(folder))
            throw InputError(folder, "RESULTS_DIR",
                             fs::exists(folder) ? "is not a folder; expected a results folder"
                                                : "no such folder; expected a results folder");
        v.statesFile = findStates(folder);
    }
    v.modelFile = modelOption.empty() ? findModel(fs::absolute(v.statesFile), v.summaryFile) : modelOption;
    if (!fs::is_regular_file(v.modelFile)) throw InputError(v.modelFile, "model", "model file does not exist");
    return v;
}

}  // namespace kneesim::program
