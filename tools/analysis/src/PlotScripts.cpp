#include "kneesim/PlotScripts.h"

#include "kneesim/ModelFile.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace kneesim {

std::string plotScriptDirectory() {
    namespace fs = std::filesystem;
    if (const char* e = std::getenv("KNEESIM_TOOLS_DIR")) return e;
    if (fs::exists(KNEESIM_TOOLS_DIR)) return KNEESIM_TOOLS_DIR;
    return (fs::path(defaultModelDirectory()).parent_path() / "tools").string();
}

bool runPlotScript(const std::string& script, const std::string& resultsDir, bool quiet) {
    const std::string cmd = "/usr/bin/python3 \"" + plotScriptDirectory() + "/" + script + "\" \"" + resultsDir +
                            "\"" + (quiet ? " > /dev/null" : "");
    if (std::system(cmd.c_str()) == 0) return true;
    std::fprintf(stderr, "warning: plotting failed (%s); the .sto and summary files are written\n", cmd.c_str());
    return false;
}

}  // namespace kneesim
