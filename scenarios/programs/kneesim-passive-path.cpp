// kneesim-passive-path: the passive flexion path of a knee model (seed Chapter 3,
// Figure 15 conditions: the laxity study's) sampled at equal flexion steps, with
// each secondary coordinate's sample-to-sample roughness (PassivePathReport.h).
//   kneesim-passive-path --max-flexion 90 --out results/passive_path           # the study's path (quasi-static)
//   kneesim-passive-path --dynamic --max-flexion 90 --out results/passive_dyn  # the forward sweep
// Writes passive_flexion.sto and roughness.md into --out. Exit codes and output
// folders: RELIABILITY.md (0 done; 1 the path failed; 2 bad input; 130/143).
#include "kneesim/InputError.h"
#include "kneesim/LaxityStudy.h"
#include "kneesim/PassivePathReport.h"
#include "program/ModelChangeOptions.h"
#include "program/NumericOption.h"
#include "program/ProgramRun.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <optional>

using namespace kneesim;

int main(int argc, char** argv) {
    CLI::App app{"kneesim-passive-path: passive flexion path sampled at equal flexion steps, with its roughness"};
    std::string studyFile = defaultLaxityStudyFile(), outDir = "results/passive_path", modelFile;
    std::optional<double> maxFlexion_deg, step_deg, tolerance, halfCycle_s;
    bool dynamic = false;
    app.add_option("--study", studyFile, "laxity study file (TOML): conditions and [passive]")->capture_default_str();
    app.add_option("--model", modelFile, "model file (TOML); default: the study file's");
    program::ModelChangeOptions modelChanges;
    modelChanges.declare(app);
    app.add_option("--out", outDir, "output directory")->capture_default_str();
    app.add_option("--max-flexion", maxFlexion_deg, "largest flexion (deg); default: the study's")
        ->check(program::FiniteRange(1.0, 120.0));
    app.add_option("--step", step_deg, "flexion step (deg); default: the study's")
        ->check(program::FiniteRange(0.05, 10.0));
    app.add_option("--tolerance", tolerance, "equilibrium tolerance (N or N m)")->check(program::FinitePositive(1e3));
    app.add_flag("--dynamic", dynamic, "the forward sweep (flexion prescribed in time) instead of the study's path");
    app.add_option("--half-cycle", halfCycle_s, "--dynamic: seconds from 0 to the maximum; default: the study's")
        ->check(program::FiniteRange(0.1, 600.0));
    return program::runMain("kneesim-passive-path", app, argc, argv, outDir, program::OutputKind::Folder,
                            [&](program::ProgramRun& run) {
                                LaxityStudy study = loadLaxityStudy(studyFile);
                                if (!modelFile.empty()) study.modelFile = modelFile;
                                study.modelChanges = modelChanges.changes();
                                study.tests = {LaxityTest::Passive};
                                LaxityOptions& o = study.options;
                                if (dynamic) o.passivePath = LaxityOptions::PassivePath::Dynamic;
                                if (maxFlexion_deg) o.passiveMaxFlexion_deg = *maxFlexion_deg;
                                if (step_deg) o.passiveStep_deg = *step_deg;
                                if (tolerance) o.equilibrium.forceTolerance = *tolerance;
                                if (halfCycle_s) o.passiveHalfCycle_s = *halfCycle_s;
                                // The sweep's samples are resampled onto the step grid: report finely enough.
                                if (dynamic) o.passiveReportInterval_s = std::min(o.passiveReportInterval_s, 0.002);

                                const LaxitySuiteResults res = runLaxityStudy(study, run.stopToken());
                                writePassivePathReport(res, o, run.out().string());
                                std::printf("passive path %s (wall %.1f s)\n",
                                            res.passive.ok ? "complete" : res.passive.failure.c_str(), res.wallSeconds);
                                run.stopIfRequested();
                                if (!res.passive.ok) run.fail(res.passive.failure);
                            });
}
