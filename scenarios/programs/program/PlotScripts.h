#pragma once
// The Python plotting scripts of tools/ (plot_laxity.py, plot_cmc.py, ...),
// run by a program on a results folder with Debian's /usr/bin/python3
// (matplotlib; ../shared/NOTES.md), without a shell (ChildProcess.h).
// Scripts are looked up in $KNEESIM_TOOLS_DIR, then the source tree's tools/
// (a build tree), then the installed share/kneesim/tools beside the models.
// Plotting is optional: a failure (no matplotlib, a script error) is a warning
// on stderr with the child's own message; the results stay as written and the
// program's exit code does not change.
#include <string>
#include <vector>

namespace kneesim::program {

/// The directory holding the plotting scripts.
std::string plotScriptDirectory();

/// Run `script` (e.g. "plot_cmc.py") on `resultsDir`; false (after the
/// warning) if it could not plot. `quiet` discards the script's stdout.
bool runPlotScript(const std::string& script, const std::string& resultsDir, bool quiet = false);

/// plot_pressure_map.py on every resultsDir/<sub>/pressure_maps holding an
/// index.json (the studies' per-condition / per-knee maps); returns the folders
/// it could not plot.
std::vector<std::string> plotPressureMapFolders(const std::string& resultsDir);

}  // namespace kneesim::program
