// kneesim-cmc: Computed Muscle Control of the lower-limb model with its 6-dof
// knee (seed Appendix C; the Chapter 4 knee-flexion task, KneeFlexionStudy.h).
//   kneesim-cmc --out results/cmc_knee_flexion           # the study file's task, 4 s
//   kneesim-cmc --capacity plain --duration 1             # the seed's reason for the change
// Writes .sto files (states, excitations, forces, ligaments, contact, tracking,
// reserves, optimizer), PNG plots, summary.json and summary.md into --out.
// Exit codes and output folders: RELIABILITY.md (0 done; 1 CMC failed, what was
// computed is in OUT.failed; 2 bad input; 130/143 interrupted after a window).
#include "kneesim/InputError.h"
#include "kneesim/KneeFlexionStudy.h"
#include "program/ModelChangeOptions.h"
#include "program/NumericOption.h"
#include "program/PlotScripts.h"
#include "program/ProgramRun.h"
#include "program/VisualizeOption.h"

#include <CLI/CLI.hpp>

#include <cstdio>

using namespace kneesim;

namespace {

// What the command line sets beyond the study itself.
struct CommandLine {
    std::string studyFile, outDir = "results/cmc_knee_flexion", optimizer, loadFrame = "ground";
    std::vector<std::string> prescribe;
    KneeFlexionExternalLoad load;
    program::ModelChangeOptions modelChanges;
    bool noPlots = false, linearPath = false;
};

// Every option, its default taken from the study file already in `st`.
void declareOptions(CLI::App& app, KneeFlexionStudy& st, CommandLine& cl) {
    KneeFlexionTaskOptions& task = st.task;
    cl.optimizer = st.settings.ipoptOnly ? "ipopt" : "exact";
    cl.linearPath = !st.settings.predictPathAcceleration;
    cl.load.columns.forceIdentifier = "load_v";
    cl.load.columns.pointIdentifier = "load_p";
    const auto positive = program::FiniteRange(1e-9, 1e9);
    app.add_option("--study", cl.studyFile, "study file (TOML)")->capture_default_str();
    app.add_option("--model", st.modelFile, "lower-limb model file (TOML)")->capture_default_str();
    cl.modelChanges.declare(app);
    app.add_option("--out", cl.outDir, "output directory")->capture_default_str();
    app.add_option("--duration", st.duration_s, "simulated time (s)")
        ->capture_default_str()
        ->check(program::FiniteRange(0.01, 600.0));
    app.add_option("--capacity", st.capacity,
                   "acceleration capacities: constrained (the seed's), coupled (secondary knee coordinates follow "
                   "--passive-path), plain (none)")
        ->capture_default_str()
        ->check(CLI::IsMember({"constrained", "coupled", "plain"}));
    app.add_option("--passive-path", st.passivePathFile, "kinematic-knee table for --capacity coupled")
        ->capture_default_str();
    app.add_option("--window", st.settings.window_s, "control window T (s)")
        ->capture_default_str()
        ->check(program::FiniteRange(1e-4, 0.1));
    app.add_option("--optimizer", cl.optimizer, "exact (dual Newton, Ipopt as fallback) or ipopt")
        ->capture_default_str()
        ->check(CLI::IsMember({"exact", "ipopt"}));
    app.add_flag("--linear-path", cl.linearPath, "path length extrapolated linearly over the window");
    app.add_option("--activation-change-time", st.settings.activationChangeTime_s,
                   "time constant (s) of the cost on each muscle's activation change over a window (0: the seed's "
                   "formulation)")
        ->capture_default_str()
        ->check(program::FiniteRange(0.0, 1e3));
    app.add_option("--accuracy", st.settings.integratorAccuracy, "integrator accuracy")
        ->capture_default_str()
        ->check(program::FiniteRange(1e-10, 1e-1));
    app.add_option("--min-flexion", task.minFlexion_deg, "knee flexion minimum (deg)")
        ->capture_default_str()
        ->check(program::FiniteRange(0.0, 120.0));
    app.add_option("--max-flexion", task.maxFlexion_deg, "knee flexion maximum (deg)")
        ->capture_default_str()
        ->check(program::FiniteRange(0.0, 120.0));
    app.add_option("--frequency", task.frequency_Hz, "knee flexion frequency (Hz)")
        ->capture_default_str()
        ->check(program::FiniteRange(0.01, 5.0));
    app.add_option("--ankle", task.ankleAngle_deg, "ankle angle to hold (deg, + dorsiflexion)")
        ->capture_default_str()
        ->check(program::FiniteRange(-60.0, 40.0));
    app.add_option("--kp", task.kneeKp, "knee Eq 17 position gain (1/s^2)")->capture_default_str()->check(positive);
    app.add_option("--kv", task.kneeKv, "knee Eq 17 speed gain (1/s)")->capture_default_str()->check(positive);
    app.add_option("--ankle-kp", task.ankleKp, "ankle position gain (1/s^2)")->capture_default_str()->check(positive);
    app.add_option("--ankle-kv", task.ankleKv, "ankle speed gain (1/s)")->capture_default_str()->check(positive);
    app.add_option("--reserve", task.reserveOptimalForce_Nm, "reserve torque per unit control (N m); 0: none")
        ->capture_default_str()
        ->check(program::FiniteNonNegative());
    app.add_option(
           "--targets", st.targetsFile,
           "OpenSim .sto/.mot whose tracked-coordinate columns replace the task's targets (must cover 0 to --duration)")
        ->check(CLI::ExistingFile);
    app.add_option("--prescribe", cl.prescribe,
                   "NAME=FILE: a coordinate of a held joint follows column NAME of a .sto/.mot; repeatable");
    app.add_option("--low-pass", st.lowPass_Hz, "zero-lag low-pass cutoff for --targets and --prescribe (Hz; 0: none)")
        ->capture_default_str()
        ->check(program::FiniteNonNegative());
    app.add_option("--external-load", cl.load.file, "OpenSim-style load file (.sto/.mot): force, point, torque columns")
        ->check(CLI::ExistingFile);
    app.add_option("--load-body", cl.load.body, "body the external load acts on; default: the model's tibia");
    app.add_option("--load-force", cl.load.columns.forceIdentifier, "force column prefix (<prefix>x, y, z; N)")
        ->capture_default_str();
    app.add_option("--load-point", cl.load.columns.pointIdentifier,
                   "point column prefix (<prefix>x, y, z; m); empty: body origin")
        ->capture_default_str();
    app.add_option("--load-torque", cl.load.columns.torqueIdentifier,
                   "torque column prefix (<prefix>x, y, z; N m); empty: none");
    app.add_option("--load-frame", cl.loadFrame, "frame of force, point and torque: ground or body")
        ->capture_default_str()
        ->check(CLI::IsMember({"ground", "body"}));
    app.add_flag("--no-plots", cl.noPlots, "skip the PNG plots");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "kneesim-cmc: Computed Muscle Control of the knee-flexion task with the 6-dof knee (seed Appendix C, Chapter "
        "4)"};
    CommandLine cl;
    cl.studyFile = defaultKneeFlexionStudyFile();
    for (int i = 1; i + 1 < argc; ++i)  // the study file's values are the other options' defaults
        if (std::string(argv[i]) == "--study") cl.studyFile = argv[i + 1];
    KneeFlexionStudy st;
    try {
        st = loadKneeFlexionStudy(cl.studyFile);
    } catch (const InputError& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
    declareOptions(app, st, cl);
    program::VisualizeOption visualize;  // every CMC window is a frame
    visualize.declare(app);
    return program::runMain(
        "kneesim-cmc", app, argc, argv, cl.outDir, program::OutputKind::Folder, [&](program::ProgramRun& run) {
            st.modelChanges = cl.modelChanges.changes();
            st.settings.ipoptOnly = cl.optimizer == "ipopt";
            st.settings.predictPathAcceleration = !cl.linearPath;
            cl.load.columns.forceExpressedIn = cl.load.columns.pointExpressedIn =
                cl.loadFrame == "body" ? LoadFrame::Body : LoadFrame::Ground;
            if (!cl.load.file.empty()) st.externalLoad = cl.load;
            for (const std::string& a : cl.prescribe) {
                const size_t eq = a.find('=');
                if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
                    throw InputError("command line", "--prescribe " + a, "expected NAME=FILE");
                st.prescribedFiles[a.substr(0, eq)] = a.substr(eq + 1);
            }
            const KneeFlexionResult r = runKneeFlexionStudy(
                st, run.stopToken(),
                {10,
                 [&](const SimTK::State& s, const MuscleCmcWindow& w, double wall) {
                     std::fprintf(stderr, "\rt = %6.2f / %.2f s  knee %6.2f deg (target %6.2f)  wall %6.1f s",
                                  s.getTime(), st.duration_s, w.value[0] * 180 / SimTK::Pi,
                                  w.target[0] * 180 / SimTK::Pi, wall);
                 },
                 visualize.observer("kneesim-cmc")});
            std::fprintf(stderr, "\n");
            for (const std::string& w : r.warnings) run.warn(w);
            writeKneeFlexionResults(st, r, run.out().string());
            if (!cl.noPlots && !program::runPlotScript("plot_cmc.py", run.out().string(), /*quiet=*/true))
                run.warn("plotting failed (plot_cmc.py); the .sto and summary files are written");
            std::printf("%s\n", kneeFlexionConsoleReport(r).c_str());
            run.stopIfRequested();  // interrupted: exit 130/143, the windows done are in OUT.interrupted
            if (r.outcome.failed) run.fail(r.outcome.failure.cause + " (results up to then are written)");
        });
}
