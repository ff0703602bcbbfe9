// kneesim-gait: the seed's Chapter 5 gait simulation (GaitStudy.h): CMC tracks
// hip, knee and ankle flexion of a measured trial over one gait cycle with
// the kinematic, the intact and the ACL-deficient knee.
//   kneesim-gait --out results/gait                         # three knees, the built-in trial
//   kneesim-gait --knees intact --cycle-fraction 0.2        # a short run of one knee
//   kneesim-gait --ik my_ik.mot --external-loads my_loads.xml --mapping my_map.toml
// Writes <out>/<knee>/ (CmcRecorder's .sto files, summary.json/md) and
// <out>/gait_cycle.json. Exit codes and output folders: RELIABILITY.md (0
// done; 1 a knee's CMC failed, what was computed is in OUT.failed; 2 bad
// input; 130/143 interrupted).
#include "kneesim/GaitReport.h"
#include "kneesim/GaitStudy.h"
#include "kneesim/InputError.h"
#include "kneesim/ModelFile.h"
#include "kneesim/SweepRunner.h"
#include "program/ModelChangeOptions.h"
#include "program/NumericOption.h"
#include "program/PlotScripts.h"
#include "program/ProgramRun.h"
#include "program/SweepProcesses.h"

#include "program/VisualizeOption.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

using namespace kneesim;
namespace fs = std::filesystem;

namespace {

struct CommandLine {
    std::string studyFile = defaultGaitStudyFile(), outDir = "results/gait";
    std::string ik, grf, externalLoads, mapping;
    std::vector<std::string> knees;
    program::ModelChangeOptions modelChanges;
    double duration_s = 0, cycleFraction = 1;
    int jobs = program::defaultSweepJobs();
    bool noPlots = false, kneeCase = false;
};

void declareOptions(CLI::App& app, CommandLine& cl) {
    app.add_option("--study", cl.studyFile, "gait study file (TOML)")->capture_default_str();
    app.add_option("--out", cl.outDir, "output directory")->capture_default_str();
    app.add_option("--knees", cl.knees, "knees to run, comma-separated (default: all of the study's)")->delimiter(',');
    app.add_option("--jobs", cl.jobs, "knees run at once as worker processes (default: all cores)")
        ->capture_default_str()
        ->check(program::WholeNumberRange(1, 256));
    cl.modelChanges.declare(app);  // every knee's model
    app.add_option("--ik", cl.ik, "OpenSim inverse-kinematics .mot (replaces the study's trial)");
    app.add_option("--grf", cl.grf, "ground-reaction .mot (replaces the ExternalLoads file's datafile)");
    app.add_option("--external-loads", cl.externalLoads, "OpenSim ExternalLoads .xml");
    app.add_option("--mapping", cl.mapping, "trial-to-model mapping (TOML, TrialMapping.h)");
    app.add_option("--duration", cl.duration_s, "simulate only this long after heel strike (s)")
        ->check(program::FiniteRange(0.01, 10.0));
    app.add_option("--cycle-fraction", cl.cycleFraction, "simulate only this fraction of the cycle")
        ->capture_default_str()
        ->check(program::FiniteRange(0.01, 1.0));
    app.add_flag("--no-plots", cl.noPlots, "skip the PNG figures");
    app.add_flag("--knee-case", cl.kneeCase, "worker: one --knees knee written into --out itself");
}

GaitStudy studyOf(const CommandLine& cl) {
    GaitStudy st = loadGaitStudy(cl.studyFile);
    if (!cl.ik.empty()) st.ikFile = cl.ik;
    if (!cl.grf.empty()) st.grfFile = cl.grf;
    if (!cl.externalLoads.empty()) st.externalLoadsFile = cl.externalLoads;
    if (!cl.mapping.empty()) st.mappingFile = cl.mapping;
    st.duration_s = cl.duration_s;
    st.cycleFraction = cl.cycleFraction;
    st.modelChanges = cl.modelChanges.changes();
    return st;
}

// Runs one knee and writes its folder; false if its CMC failed.
void runKnee(program::ProgramRun& run, const GaitStudy& st, const std::string& knee, const std::string& dir, bool quiet,
             const FrameObserver& frame = {}) {
    const GaitKneeResult r = runGaitKnee(
        st, knee, run.stopToken(),
        {10,
         [&](const KneeModel& model, const SimTK::State& s, const MuscleCmcWindow& w, double wall) {
             if (quiet) return;
             // The largest tracking error of the window, with its coordinate (deg or m).
             size_t worst = 0;
             for (size_t i = 1; i < w.error.size(); ++i)
                 if (std::abs(w.error[i]) > std::abs(w.error[worst])) worst = i;
             if (w.error.empty() || worst >= st.tracked.size()) return;
             double unit = 180 / SimTK::Pi;
             for (const auto& c : model.coordinates())
                 if (c.name == st.tracked[worst].coordinate && !c.rotational) unit = 1;
             std::fprintf(stderr, "\r%-14s t = %6.3f s  worst tracking: %-14s %+7.2f  wall %6.1f s", knee.c_str(),
                          s.getTime(), st.tracked[worst].coordinate.c_str(), w.error[worst] * unit, wall);
         },
         frame});
    if (!quiet) std::fprintf(stderr, "\n");
    writeGaitKneeResults(st, r, dir);
    std::printf("%s\n", gaitKneeConsoleReport(r).c_str());
    if (r.outcome.failed) run.fail(knee + ": " + r.outcome.failure.cause + " (results up to then are written)");
    run.stopIfRequested();
}

void runWorkers(program::ProgramRun& run, const CommandLine& cl, const GaitStudy& st,
                const std::vector<std::string>& knees) {
    std::vector<SweepCase> cases;
    for (const std::string& k : knees) cases.push_back({k, {}, k});
    SweepOptions opt;
    opt.jobs = cl.jobs;
    const std::string self = program::selfExecutable();
    const SweepSummary s = runSweep(
        cases, run.out(), opt, program::processExecutor([&](const SweepCase& c, const fs::path& folder) {
            std::vector<std::string> argv = {self,
                                             "--study",
                                             cl.studyFile,
                                             "--knees",
                                             c.configuration,
                                             "--knee-case",
                                             "--cycle-fraction",
                                             program::exactNumberArgument(cl.cycleFraction),
                                             "--out",
                                             folder.string()};
            if (cl.duration_s > 0) argv.insert(argv.end(), {"--duration", program::exactNumberArgument(cl.duration_s)});
            for (const auto& [opt, v] :
                 {std::pair{"--ik", cl.ik}, std::pair{"--grf", cl.grf}, std::pair{"--external-loads", cl.externalLoads},
                  std::pair{"--mapping", cl.mapping}})
                if (!v.empty()) argv.insert(argv.end(), {opt, v});
            for (const std::string& a : st.modelChanges.arguments()) argv.push_back(a);
            return argv;
        }),
        run.stopToken(), [](const SweepProgress& p) { std::fprintf(stderr, "\rgait: %-70s", p.line().c_str()); });
    std::fprintf(stderr, "\n");
    // The sweep's per-case folders (a worker's results folder: complete, or
    // its .failed / .interrupted with the windows computed) become <out>/<knee>/;
    // the manifest, which names them under cases/, goes (run.json keeps each
    // knee's error).
    for (const SweepCaseRecord& r : s.records) {
        for (const char* suffix : {"", ".failed", ".interrupted"}) {
            const fs::path from = run.out() / "cases" / (r.sweepCase.id + suffix);
            if (fs::exists(from) && !fs::exists(run.out() / r.sweepCase.id))
                fs::rename(from, run.out() / r.sweepCase.id);
        }
        if (r.status == "done") std::printf("%s: done in %.1f s wall\n", r.sweepCase.id.c_str(), r.wall_s);
        // The worker's error already names its knee (runKnee's failure line).
        if (r.status == "failed")
            run.fail(r.error.find(r.sweepCase.id + ":") != std::string::npos ? r.error
                                                                             : r.sweepCase.id + ": " + r.error);
    }
    std::error_code ec;
    fs::remove_all(run.out() / "cases", ec);
    fs::remove(run.out() / "manifest.json", ec);
    run.stopIfRequested();
}

// The comparison of the knees that ran (GaitReport.h; a failed knee's record
// is analysed as far as it goes), then its figures. Written whatever the
// knees' outcomes, so that a failed knee's neighbours are compared.
void writeComparison(program::ProgramRun& run, const CommandLine& cl, const GaitStudy& st,
                     const std::vector<std::string>& knees) {
    GaitReportInputs in{run.out().string(), {}, st.reportFile};
    for (const std::string& k : knees)
        if (fs::exists(run.out() / k / "states.sto")) in.knees.emplace_back(k, st.knee(k).modelFile);
    if (in.knees.empty()) return;
    GaitReportResult r;
    try {
        r = writeGaitReport(in);
    } catch (const std::exception& e) {  // the knees' results stay; the run is not a success
        run.fail(std::string("the comparison of the knees: ") + e.what());
        return;
    }
    for (const std::string& why : r.notAnalysed) run.warn("comparison: not analysed: " + why);
    std::printf("gait comparison of %zu knee(s): %s\n", r.knees.size(), (run.out() / "summary.md").c_str());
    if (!cl.noPlots && !program::runPlotScript("plot_gait.py", run.out().string(), /*quiet=*/true))
        run.warn("plotting failed (plot_gait.py); the .sto and summary files are written");
    if (!cl.noPlots)
        for (const std::string& f : program::plotPressureMapFolders(run.out().string()))
            run.warn("plotting failed (plot_pressure_map.py, " + f + "); the maps' tables are written");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"kneesim-gait: gait with a kinematic, an intact and an ACL-deficient knee (seed Chapter 5)"};
    CommandLine cl;
    declareOptions(app, cl);
    // Every CMC window is a frame; the knees then run in this process one after
    // another (as with --jobs 1), each in its own window.
    program::VisualizeOption visualize;
    visualize.declare(app);
    return program::runMain(
        "kneesim-gait", app, argc, argv, cl.outDir, program::OutputKind::Folder, [&](program::ProgramRun& run) {
            const GaitStudy st = studyOf(cl);
            std::vector<std::string> knees = cl.knees;
            if (knees.empty())
                for (const GaitKnee& k : st.knees) knees.push_back(k.name);
            std::set<std::string> seen;
            for (const std::string& k : knees) {
                st.knee(k);  // InputError before any run
                if (!seen.insert(k).second) throw InputError("command line", "--knees", "'" + k + "' is listed twice");
            }
            if (cl.kneeCase) {
                if (knees.size() != 1) throw InputError("command line", "--knee-case", "needs exactly one --knees");
                runKnee(run, st, knees[0], run.out().string(), /*quiet=*/true);
                return;
            }
            // Bad input is found here, before any knee runs (exit 2, nothing written).
            const GaitCycle cycle = findStudyGaitCycle(st);
            for (const std::string& k : knees) {
                const KneeModel model(loadChangedModel(st.knee(k).modelFile, st.knee(k).model, st.modelChanges,
                                                       "model changes of the " + k + " knee"));
                loadGaitTrial(st, model);
            }
            writeGaitCycleJson(st, cycle, run.file("gait_cycle.json"));
            const FrameObserver frame = visualize.observer("kneesim-gait");
            if (cl.jobs > 1 && knees.size() > 1 && !visualize.enabled())
                runWorkers(run, cl, st, knees);
            else
                for (const std::string& k : knees) {
                    runKnee(run, st, k, run.file(k), false, frame);
                    visualize.close();  // the knee's model is gone; the next gets a new window
                }
            writeComparison(run, cl, st, knees);
        });
}
