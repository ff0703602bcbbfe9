#pragma once
// The Python plotting scripts of tools/ (plot_laxity.py, plot_cmc.py, ...),
// run on a results directory with Debian's /usr/bin/python3 (matplotlib).
// Scripts are looked up in $KNEESIM_TOOLS_DIR, then the source tree's tools/
// (a build tree), then the installed share/kneesim/tools beside the models.
#include <string>

namespace kneesim {

/// The directory holding the plotting scripts.
std::string plotScriptDirectory();

/// Run `script` (e.g. "plot_cmc.py") on `resultsDir`. Plotting is optional:
/// on failure it prints a warning naming the command and returns false; the
/// results already written stay as they are.
bool runPlotScript(const std::string& script, const std::string& resultsDir, bool quiet = false);

}  // namespace kneesim
