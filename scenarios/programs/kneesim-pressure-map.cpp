// kneesim-pressure-map RESULTS_DIR [--times t1,t2 | --peaks] [--out DIR] [--no-plots]:
// contact pressure maps (PressureMaps.h) of a finished run, from its states.sto
// and the model its summary.json records: per instant a per-triangle table and
// the instant's force, centre of pressure and area, then the figures
// (tools/plot_pressure_map.py). Default instants (--peaks): the largest total
// and per-plateau contact force and the largest knee flexion. Writes into
// RESULTS_DIR/pressure_maps (or --out), file by file atomically (the results
// folder is an input, so it is not replaced as the simulation programs replace
// --out). Exit codes (RELIABILITY.md): 0 written; 2 bad input (no states.sto, a
// model that cannot be loaded, a time outside the run); 1 anything else.
#include "kneesim/PressureMaps.h"
#include "program/PlotScripts.h"
#include "program/ProgramRun.h"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
    using namespace kneesim;
    CLI::App app{"kneesim-pressure-map: per-triangle contact pressure maps of a finished run (seed Eq 4)"};
    std::string dir, out;
    std::vector<double> times;
    bool peaks = false, noPlots = false;
    app.add_option("RESULTS_DIR", dir, "a results folder with states.sto and summary.json")->required();
    auto* t = app.add_option("--times", times, "map these times (s), comma-separated")->delimiter(',');
    app.add_flag("--peaks", peaks, "map the contact force peaks and the flexion peak (the default)")->excludes(t);
    app.add_option("--out", out, "output folder (default RESULTS_DIR/pressure_maps)");
    app.add_flag("--no-plots", noPlots, "skip the PNG figures");
    return program::runMain(
        "kneesim-pressure-map", app, argc, argv, dir, program::OutputKind::InPlace, [&](program::ProgramRun& run) {
            if (out.empty()) out = (std::filesystem::path(dir) / "pressure_maps").string();
            const std::vector<PressureMapRecord> maps = writePressureMapsForResults(dir, times, out);
            for (const PressureMapRecord& m : maps)
                std::cout << out << "/" << m.csvFile << ": t = " << m.instant.time_s << " s, " << m.instant.reason
                          << ", force " << m.totalForce_N << " N, area " << 1e6 * m.totalArea_m2 << " mm^2\n";
            if (!noPlots && !program::runPlotScript("plot_pressure_map.py", out, /*quiet=*/true))
                run.warn("plotting failed (plot_pressure_map.py); the tables are written");
        });
}
