#include "program/PlotScripts.h"

#include "program/ChildProcess.h"

#include "kneesim/ModelFile.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace kneesim::program {

namespace {
const char* const kPython = "/usr/bin/python3";  // Debian's, which sees python3-matplotlib (NOTES.md)
}

std::string plotScriptDirectory() {
    namespace fs = std::filesystem;
    if (const char* e = std::getenv("KNEESIM_TOOLS_DIR")) return e;
    if (fs::exists(KNEESIM_TOOLS_DIR)) return KNEESIM_TOOLS_DIR;
    return (fs::path(defaultModelDirectory()).parent_path() / "tools").string();
}

bool runPlotScript(const std::string& script, const std::string& resultsDir, bool quiet) {
    const std::string path = plotScriptDirectory() + "/" + script;
    const ChildResult r = runChildProcess({kPython, path, resultsDir}, quiet);
    if (r.succeeded()) return true;
    std::string why = !r.started ? r.error
                      : r.signal ? "killed by signal " + std::to_string(r.signal)
                                 : "exit code " + std::to_string(r.exitCode);
    if (r.stderrText.find("No module named 'matplotlib'") != std::string::npos)
        why = "matplotlib is not installed for " + std::string(kPython) + " (Debian: python3-matplotlib)";
    std::fprintf(stderr, "warning: plotting with %s failed (%s); the .sto and summary files are written\n",
                 script.c_str(), why.c_str());
    if (!r.stderrText.empty())
        std::fprintf(stderr, "%s%s", r.stderrText.c_str(), r.stderrText.back() == '\n' ? "" : "\n");
    return false;
}

std::vector<std::string> plotPressureMapFolders(const std::string& resultsDir) {
    namespace fs = std::filesystem;
    std::vector<std::string> failed;
    std::error_code ec;
    std::vector<fs::path> folders;
    for (const fs::directory_entry& e : fs::directory_iterator(resultsDir, ec))
        if (e.is_directory() && fs::exists(e.path() / "pressure_maps" / "index.json"))
            folders.push_back(e.path() / "pressure_maps");
    std::sort(folders.begin(), folders.end());
    for (const fs::path& f : folders)
        if (!runPlotScript("plot_pressure_map.py", f.string(), /*quiet=*/true)) failed.push_back(f.string());
    return failed;
}

}  // namespace kneesim::program
