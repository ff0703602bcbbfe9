// kneesim-laxity: the seed's Chapter 3 laxity suite (passive flexion; AP, IE and
// VV stiffness tests; ligament function) on any knee model file (LaxityStudy.h).
//   kneesim-laxity --out results/laxity                    # the study file's knee, all tests
//   kneesim-laxity --tests ap --angles 30 --remove aACL,pACL
// Writes .sto files, PNG plots, summary.json and summary.md into --out.
// Exit codes and output folders: RELIABILITY.md (0 every run converged; 1 a run
// failed, all in OUT.failed; 2 bad input; 130/143 interrupted between load steps).
#include "kneesim/InputError.h"
#include "kneesim/LaxityStudy.h"
#include "program/ModelChangeOptions.h"
#include "program/NumericOption.h"
#include "program/PlotScripts.h"
#include "program/ProgramRun.h"
#include "program/VisualizeOption.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>

using namespace kneesim;

int main(int argc, char** argv) {
    CLI::App app{
        "kneesim-laxity: Chapter 3 knee laxity suite (passive flexion, AP/IE/VV stiffness, ligament function)"};
    std::string studyFile = defaultLaxityStudyFile(), outDir = "results/laxity", modelFile;
    std::vector<std::string> tests;
    std::vector<double> angles;
    std::optional<int> steps, settleAttempts;
    std::optional<double> apOffset_mm, passiveMax_deg, tolerance;
    bool noPlots = false, passiveDynamic = false;
    app.add_option("--study", studyFile, "study file (TOML)")->capture_default_str();
    app.add_option("--model", modelFile, "model file (TOML); default: the study file's");
    app.add_option("--tests", tests, "comma-separated: passive, ap, ie, vv")->delimiter(',');
    app.add_option("--angles", angles, "flexion angles (deg) for every load test; default: the study's per test")
        ->delimiter(',')
        ->check(program::FiniteRange(0.0, 120.0));
    program::ModelChangeOptions modelChanges;
    modelChanges.declare(app);
    app.add_option("--out", outDir, "output directory")->capture_default_str();
    app.add_option("--steps", steps, "load steps from zero to each peak")->check(program::FiniteRange(1, 200));
    app.add_option("--ap-offset-ml-mm", apOffset_mm, "medial(-)/lateral(+) offset of the AP force point (mm)")
        ->check(program::FiniteRange(-50.0, 50.0));
    app.add_option("--passive-max-flexion", passiveMax_deg, "passive flexion peak (deg)")
        ->check(program::FiniteRange(1.0, 120.0));
    app.add_option("--tolerance", tolerance, "equilibrium tolerance (N or N m)")->check(program::FinitePositive(1e3));
    app.add_option("--settle-attempts", settleAttempts, "damped dynamic settles where the static solver fails")
        ->check(program::FiniteRange(0, 10));
    app.add_flag("--passive-dynamic", passiveDynamic,
                 "passive flexion as the forward sweep 0 -> max -> 0 in time (undamped: it rings about the path) "
                 "instead of the study's path");
    app.add_flag("--no-plots", noPlots, "skip the PNG plots");
    program::VisualizeOption visualize;  // each equilibrium found is a frame
    visualize.declare(app);
    return program::runMain(
        "kneesim-laxity", app, argc, argv, outDir, program::OutputKind::Folder, [&](program::ProgramRun& run) {
            LaxityStudy study = loadLaxityStudy(studyFile);
            if (!modelFile.empty()) study.modelFile = modelFile;
            if (!tests.empty()) study.tests.clear();
            for (const auto& t : tests) study.tests.push_back(parseLaxityTest(t, "--tests"));
            if (!angles.empty())
                for (auto& [test, list] : study.angles_deg) list = angles;
            study.modelChanges = modelChanges.changes();
            if (steps) study.options.loadSteps = *steps;
            if (apOffset_mm) study.options.apApplicationOffsetML_m = *apOffset_mm / 1000;
            if (passiveMax_deg) study.options.passiveMaxFlexion_deg = *passiveMax_deg;
            if (passiveDynamic) study.options.passivePath = LaxityOptions::PassivePath::Dynamic;
            if (tolerance) study.options.equilibrium.forceTolerance = *tolerance;
            if (settleAttempts) study.options.settleAttempts = *settleAttempts;
            study.options.frame = visualize.observer("kneesim-laxity");

            const LaxitySuiteResults res = runLaxityStudy(study, run.stopToken(), [](const LaxityProgress& p) {
                if (!p.warning.empty())
                    std::fprintf(stderr, "\nwarning: %s: %s\n", p.what.c_str(), p.warning.c_str());
                else
                    std::fprintf(stderr, "\r[%d/%d] %-40s", p.done, p.total, p.what.c_str());
                std::fflush(stderr);
            });
            std::fprintf(stderr, "\n");
            writeLaxityReport(res, run.out().string());
            if (!noPlots && !program::runPlotScript("plot_laxity.py", run.out().string()))
                run.warn("plotting failed (plot_laxity.py); the .sto and summary files are written");
            std::printf("laxity suite: %d of %d runs complete, wall time %.1f s\n", res.runs - res.failedRuns, res.runs,
                        res.wallSeconds);
            run.stopIfRequested();  // interrupted: exit 130/143, results kept in OUT.interrupted
            if (res.failedRuns > 0)
                run.fail(std::to_string(res.failedRuns) + " of " + std::to_string(res.runs) +
                         " laxity runs failed (summary.md)");
        });
}
