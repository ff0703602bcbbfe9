#pragma once
// KneeFlexionStudy: the seed's Chapter 4 knee-flexion task under Computed Muscle
// Control as one study (KneeSim::scenarios):
//   configuration (a study file, models/studies/knee_flexion.toml, plus
//   command-line changes: targets or prescribed motions from .sto/.mot files,
//   an external load) -> runKneeFlexionStudy() -> KneeFlexionResult ->
//   writeKneeFlexionResults() (CmcRecorder's .sto files, summary.json via
//   nlohmann-json, summary.md).
// The task is KneeFlexionTask.h, the controller MuscleCmc (KneeSim::cmc).
#include "kneesim/CmcRecorder.h"
#include "kneesim/ExternalLoadSeries.h"
#include "kneesim/KneeFlexionTask.h"
#include "kneesim/ModelOverride.h"
#include "kneesim/MuscleCmc.h"
#include "kneesim/StudyLoadFile.h"
#include "kneesim/StudyRun.h"

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace kneesim {

/// An OpenSim-style external load (ExternalLoadSeries.h) on one body.
struct KneeFlexionExternalLoad {
    std::string file;
    std::string body;  ///< empty: the model's tibia (KneeModel::tibiaBodyName)
    ExternalLoadColumns columns;
};

struct KneeFlexionStudy {
    std::string studyFile, modelFile;
    double duration_s = KneeFlexionTaskOptions::kUnset;
    KneeFlexionTaskOptions task;
    MuscleCmcSettings settings;
    std::string capacity;         ///< "constrained", "coupled" or "plain" (sets settings.capacityMode)
    std::string passivePathFile;  ///< kinematic-knee table, read for capacity "coupled"
    /// A .sto/.mot whose columns named like the tracked coordinates replace
    /// their targets (must cover 0 to duration_s).
    std::string targetsFile;
    /// Coordinate of a held joint -> motion file with a column of that name.
    std::map<std::string, std::string> prescribedFiles;
    double lowPass_Hz = 0;  ///< zero-lag low-pass of targets and prescribed motions; 0: none
    std::optional<KneeFlexionExternalLoad> externalLoad;
    /// State-dependent loads (StudyLoadFile.h: AngleLinearLoad, AngleTorsionSpring)
    /// added to the model as force elements; their bodies must be the model's.
    std::vector<NamedLinearLoad> linearLoads;
    std::vector<NamedTorsionSpring> torsionSprings;
    /// When set, the model run instead of reading modelFile (a ModelSpec built
    /// or edited in memory, e.g. from Python); modelFile still names it.
    std::shared_ptr<const ModelSpec> model;
    /// Ligament changes applied to the model's data before it is built
    /// (--remove, --set: ModelOverride.h), e.g. a sweep case's perturbation.
    ModelChanges modelChanges;
};

/// models/studies/knee_flexion.toml of the built-in models.
std::string defaultKneeFlexionStudyFile();

/// Read a knee-flexion study file (every key required, unknown keys refused).
KneeFlexionStudy loadKneeFlexionStudy(const std::string& path);

/// Everything a run produced; move-only (the recorder refers to the model and
/// the controller it owns).
struct KneeFlexionResult {
    std::unique_ptr<KneeModel> model;
    std::unique_ptr<MuscleCmc> cmc;
    std::unique_ptr<CmcRecorder> recorder;
    double simulated_s = 0, wall_s = 0;
    StudyOutcome outcome;               ///< failed: the CMC failure (its time and cause); interrupted: stopped
    std::vector<std::string> warnings;  ///< about the inputs (e.g. the unit a .mot column was read in)
};

/// Called every `every` windows with the state at the window's end and its record.
struct KneeFlexionProgress {
    int every = 10;
    std::function<void(const SimTK::State&, const MuscleCmcWindow&, double wall_s)> report;
    /// Called after every window (not only every `every`), e.g. a live view.
    FrameObserver frame;
};

/// The ranges a knee-flexion study can run, checked whoever filled it in
/// (study file, kneesim-cmc's options, Python): duration 0.01-600 s, window
/// 0.1-100 ms, accuracy 1e-10-0.1, activation change time 0-1000 s, low-pass
/// 0-10 kHz, flexion 0-120 deg, frequency 0.01-5 Hz, ankle -60-40 deg, gains in
/// (0, 1e9], reserve 0-1e9 N m. InputError naming the field; runKneeFlexionStudy
/// calls it before any work.
void checkKneeFlexionStudy(const KneeFlexionStudy& study);

/// Build the model and the task (InputError for bad input, before any window),
/// then run CMC to duration_s. `stop` is polled before every window. A CMC
/// failure is recorded in the result (outcome.failure), not thrown; a set-up
/// failure that is not bad input (e.g. a muscle with no fiber equilibrium at
/// the start posture) is thrown as CmcError at the start time.
KneeFlexionResult runKneeFlexionStudy(const KneeFlexionStudy& study, StopToken stop = {},
                                      const KneeFlexionProgress& progress = {});

/// Write the recorder's tables, summary.json and summary.md into outDir
/// (created if needed; each file replaced atomically; the folder is the
/// caller's choice).
void writeKneeFlexionResults(const KneeFlexionStudy& study, const KneeFlexionResult& result, const std::string& outDir);

/// The console report: CPU time per step, integration counts, tracking.
std::string kneeFlexionConsoleReport(const KneeFlexionResult& result);

}  // namespace kneesim
