// kneesim-loading: the seed's Chapter 4 loading study (LoadingStudy.h): the
// knee-flexion task under CMC against the elastic and the inertial load,
// compared (Figures 34-38), and the ligament sensitivity sweep (Figure 39).
//   kneesim-loading --out results/loading                      # both conditions + comparison
//   kneesim-loading --condition elastic --set LCL.stiffness*=2  # one condition, a changed model
//   kneesim-loading --sensitivity --jobs 2 --out results/loading_sensitivity [--resume]
// Exit codes and output folders: RELIABILITY.md (0 done; 1 a run or a sweep
// case failed, what was computed is in OUT.failed; 2 bad input; 130/143
// interrupted: OUT.interrupted, which --resume continues from).
#include "kneesim/InputError.h"
#include "kneesim/LoadingReport.h"
#include "kneesim/LoadingSensitivity.h"
#include "kneesim/SweepRunner.h"
#include "program/ModelChangeOptions.h"
#include "program/NumericOption.h"
#include "program/PlotScripts.h"
#include "program/ProgramRun.h"
#include "program/SweepProcesses.h"
#include "program/VisualizeOption.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

using namespace kneesim;
namespace fs = std::filesystem;

namespace {

struct CommandLine {
    std::string studyFile = defaultLoadingStudyFile(), outDir = "results/loading";
    std::vector<std::string> conditions;
    program::ModelChangeOptions modelChanges;
    double duration_s = 0;  // 0: the study's
    bool noPlots = false, sweepCase = false, sensitivity = false, resume = false;
    int jobs = program::defaultSweepJobs();
};

void declareOptions(CLI::App& app, CommandLine& cl) {
    app.add_option("--study", cl.studyFile, "loading study file (TOML)")->capture_default_str();
    app.add_option("--out", cl.outDir, "output directory")->capture_default_str();
    app.add_option("--condition", cl.conditions, "run only this condition (repeatable); default: all");
    cl.modelChanges.declare(app);
    app.add_option("--duration", cl.duration_s, "simulated time (s); default: the study's")
        ->check(program::FiniteRange(0.01, 600.0));
    app.add_flag("--no-plots", cl.noPlots, "skip the PNG figures");
    app.add_flag("--sensitivity", cl.sensitivity,
                 "run the ligament sensitivity sweep (Figure 39) instead: every bundle's reference strain and "
                 "stiffness perturbed under every condition, one worker process per case");
    app.add_option("--jobs", cl.jobs, "sweep worker processes (default: all cores)")
        ->capture_default_str()
        ->check(program::WholeNumberRange(1, 256));
    app.add_flag("--resume", cl.resume,
                 "sweep: take complete cases from an earlier sweep at --out (or its .interrupted / .failed)");
    app.add_flag("--sweep-case", cl.sweepCase,
                 "one sweep case: a single --condition written into --out itself, CMC tables in cmc/, no plots");
}

void runConditions(program::ProgramRun& run, const LoadingStudy& st, const CommandLine& cl, const ModelChanges& changes,
                   program::VisualizeOption& visualize) {
    const FrameObserver frame = visualize.observer("kneesim-loading");
    std::vector<std::string> names = cl.conditions;
    if (names.empty())
        for (const LoadingCondition& c : st.conditions) names.push_back(c.name);
    for (const std::string& n : names) st.condition(n);  // InputError before any run
    if (cl.sweepCase && names.size() != 1)
        throw InputError("command line", "--sweep-case", "needs exactly one --condition");
    std::vector<LoadingConditionResult> results;
    for (const std::string& n : names) {
        results.push_back(runLoadingCondition(
            st, n, changes, run.stopToken(),
            [&](const SimTK::State& s, const MuscleCmcWindow& w, double wall) {
                if (cl.sweepCase) return;
                std::fprintf(stderr, "\r%-10s t = %5.2f / %.2f s  knee %6.2f deg (target %6.2f)  wall %6.1f s",
                             n.c_str(), s.getTime(), st.flexion.duration_s, w.value[0] * 180 / SimTK::Pi,
                             w.target[0] * 180 / SimTK::Pi, wall);
            },
            frame));
        visualize.close();  // the condition's model goes with its result; the next one gets a new window
        if (!cl.sweepCase) std::fprintf(stderr, "\n");
        const LoadingConditionResult& r = results.back();
        for (const std::string& w : r.run.warnings) run.warn(w);
        for (const std::string& w : r.analysisWarnings) run.warn(w);
        writeLoadingCondition(st, r, cl.sweepCase ? run.out().string() : run.file(n), /*allTables=*/!cl.sweepCase);
        // Where the time went (CPU per simulated s by CMC step, integration
        // counts, tracking), then the one line a sweep case prints too.
        if (!cl.sweepCase) std::printf("%s\n", kneeFlexionConsoleReport(r.run).c_str());
        const double sim = r.run.simulated_s > 0 ? r.run.simulated_s : 1.0;
        std::printf(
            "%s: %.2f s simulated in %.1f s wall (%.2f wall-s per simulated s; %.2f CPU-s per simulated s in "
            "the CMC windows)\n",
            n.c_str(), r.run.simulated_s, r.run.wall_s, r.run.wall_s / sim, r.cpuInWindows_s / sim);
        if (r.run.outcome.failed)
            run.fail(n + ": " + r.run.outcome.failure.cause + " (results up to then are written)");
        run.stopIfRequested();
    }
    if (cl.sweepCase) return;
    if (const std::optional<LoadingComparison> cmp = compareAndWriteLoading(st, results, run.out().string())) {
        for (const LoadingCheck& c : cmp->checks)
            std::printf("%s %s: %s\n", c.passed ? "agrees:   " : "DISAGREES:", c.finding.c_str(), c.measured.c_str());
    }
    if (!cl.noPlots && !program::runPlotScript("plot_loading.py", run.out().string(), /*quiet=*/true))
        run.warn("plotting failed (plot_loading.py); the .sto and summary files are written");
    if (!cl.noPlots)
        for (const std::string& f : program::plotPressureMapFolders(run.out().string()))
            run.warn("plotting failed (plot_pressure_map.py, " + f + "); the maps' tables are written");
}

// The inputs a sweep case's result depends on: the study, task, loads and
// model files' text and the simulated time (resume takes cases only from a
// sweep with the same).
std::string sweepFingerprint(const LoadingStudy& st, double duration_s) {
    std::string all;
    for (const std::string& f : {st.studyFile, st.flexion.studyFile, st.loadsFile, st.flexion.modelFile}) {
        std::ifstream in(f);
        std::stringstream ss;
        ss << in.rdbuf();
        all += f + "\n" + ss.str() + "\n";
    }
    char d[64];
    std::snprintf(d, sizeof d, "%.17g", duration_s);
    char h[32];
    std::snprintf(h, sizeof h, "%016zx", std::hash<std::string>{}(all + d));
    return std::string("duration ") + d + " s, inputs " + h;
}

void runSensitivity(program::ProgramRun& run, const LoadingStudy& st, const CommandLine& cl) {
    if (cl.modelChanges.given() || !cl.conditions.empty())
        throw InputError("command line", "--sensitivity",
                         "takes neither --set nor --remove nor --condition (the sweep sets them)");
    const std::vector<SweepCase> cases = loadingSensitivityCases(st);
    checkSweepCasesAgainstModel(st, cases);  // an unknown bundle is bad input, before any case runs
    SweepOptions opt;
    opt.jobs = cl.jobs;
    if (cl.resume) {
        const fs::path out(cl.outDir);
        opt.resumeFrom = {program::RunFolder::sibling(out, ".interrupted"), out,
                          program::RunFolder::sibling(out, ".failed")};
    }
    const std::string self = program::selfExecutable();
    const double duration = st.flexion.duration_s;
    opt.fingerprint = sweepFingerprint(st, duration);
    const SweepSummary s = runSweep(
        cases, run.out(), opt, program::processExecutor([&](const SweepCase& c, const fs::path& folder) {
            std::vector<std::string> argv = {self,
                                             "--study",
                                             cl.studyFile,
                                             "--condition",
                                             c.configuration,
                                             "--sweep-case",
                                             "--duration",
                                             program::exactNumberArgument(duration),
                                             "--out",
                                             folder.string()};
            for (const std::string& o : c.modelOverrides) argv.insert(argv.end(), {"--set", o});
            return argv;
        }),
        run.stopToken(), [](const SweepProgress& p) { std::fprintf(stderr, "\rsweep: %-70s", p.line().c_str()); });
    std::fprintf(stderr, "\n");
    const std::vector<LoadingSensitivityRow> rows = loadingSensitivityTable(st, s, run.out());
    writeLoadingSensitivity(st, rows, s, cl.jobs, run.out());
    std::printf(
        "sensitivity sweep: %zu cases (%d run, %d resumed, %d failed, %d not run) in %.1f s wall with %d "
        "worker(s): %.2f cases run per minute, %.1f s of simulation each\n",
        s.records.size(), s.done, s.resumed, s.failed, s.notRun, s.wall_s, cl.jobs, sweepCasesPerMinute(s), duration);
    for (const SweepCaseRecord& r : s.records)
        if (r.status == "failed") run.warn("case " + r.sweepCase.id + " failed: " + r.error);
    for (const std::string& why : s.resumeSkipped) run.warn("--resume did not use " + why);
    run.stopIfRequested();  // interrupted: the cases done and the manifest are in OUT.interrupted
    if (!cl.noPlots && !program::runPlotScript("plot_sensitivity.py", run.out().string(), /*quiet=*/true))
        run.warn("plotting failed (plot_sensitivity.py); the tables are written");
    if (s.failed > 0)
        run.fail(std::to_string(s.failed) + " of " + std::to_string(s.records.size()) +
                 " sweep cases failed (manifest.json has each error)");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "kneesim-loading: the knee-flexion task against elastic and inertial loads (seed Chapter 4), "
        "their comparison and the ligament sensitivity sweep"};
    CommandLine cl;
    declareOptions(app, cl);
    program::VisualizeOption visualize;  // every CMC window of each condition is a frame (not with --sensitivity)
    visualize.declare(app);
    return program::runMain("kneesim-loading", app, argc, argv, cl.outDir, program::OutputKind::Folder,
                            [&](program::ProgramRun& run) {
                                LoadingStudy st = loadLoadingStudy(cl.studyFile);
                                if (cl.duration_s > 0) st.flexion.duration_s = cl.duration_s;
                                if (!(st.analysis.from_s < st.flexion.duration_s)) {
                                    run.warn("--duration is not beyond the analysed span's start (from_s = " +
                                             std::to_string(st.analysis.from_s) + " s): the whole run is analysed");
                                    st.analysis.from_s = 0;
                                }
                                const ModelChanges changes = cl.modelChanges.changes();
                                if (cl.sensitivity && visualize.enabled())
                                    throw InputError("command line", "--visualize",
                                                     "not with --sensitivity (its cases run in worker processes)");
                                if (cl.sensitivity)
                                    runSensitivity(run, st, cl);
                                else
                                    runConditions(run, st, cl, changes, visualize);
                            });
}
