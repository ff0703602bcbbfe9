// kneesim-gait-report RESULTS_DIR [--report FILE] [--no-plots]: (re)write the
// gait comparison (summary.md, summary.json, per-knee gait_series.sto and
// gait_phases.sto, and the figures) from knee result folders already in
// RESULTS_DIR (after --resume, or to glue runs made apart). Writes into
// RESULTS_DIR itself, file by file atomically (the knee folders are inputs,
// so the folder is not replaced as the simulation programs replace --out).
#include "kneesim/GaitReport.h"
#include "kneesim/InputError.h"
#include "program/PlotScripts.h"
#include "program/ProgramRun.h"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
    using namespace kneesim;
    CLI::App app{"kneesim-gait-report: the gait comparison of the knee variants (seed Chapter 5, Figures 43-50)"};
    std::string dir, report = defaultGaitReportFile();
    bool noPlots = false;
    app.add_option("RESULTS_DIR", dir, "folder holding gait_cycle.json and one folder per knee")->required();
    app.add_option("--report", report, "the gait report file")->capture_default_str();
    app.add_flag("--no-plots", noPlots, "skip the PNG figures");
    return program::runMain(
        "kneesim-gait-report", app, argc, argv, dir, program::OutputKind::InPlace, [&](program::ProgramRun& run) {
            if (!std::filesystem::is_directory(dir)) throw InputError(dir, "", "not a folder");
            const GaitReportResult r = writeGaitReport({dir, {}, report});
            std::cout << "gait comparison of " << r.knees.size() << " knee(s) written to " << dir << "/summary.md\n";
            for (const std::string& k : r.missingKnees) std::cout << "  not run: " << k << "\n";
            for (const std::string& why : r.notAnalysed) run.warn("not analysed: " + why);
            if (!noPlots && !program::runPlotScript("plot_gait.py", dir, /*quiet=*/true))
                run.warn("plotting failed (plot_gait.py); the .sto and summary files are written");
            if (!noPlots)
                for (const std::string& f : program::plotPressureMapFolders(dir))
                    run.warn("plotting failed (plot_pressure_map.py, " + f + "); the maps' tables are written");
        });
}
