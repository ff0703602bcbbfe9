#pragma once
// GaitStudy: the seed's Chapter 5 gait simulation (KneeSim::scenarios):
//   configuration (models/studies/gait.toml plus command-line changes: another
//   trial, a shorter run) -> loadGaitTrial() (the measured trial: cycle,
//   mapped and filtered kinematics, the modelled foot's loads) ->
//   runGaitKnee(study, trial, knee) -> GaitKneeResult -> writeGaitKneeResults()
//   (CmcRecorder's .sto files, summary.json/md) and writeGaitCycleJson().
// The task is GaitTask.h, the controller MuscleCmc (KneeSim::cmc). The
// comparison of the knees (figures, the seed's numbers) is GaitReport's.
//
// Simulated span: cycle start - lead_in_s to the cycle's end (or the part a
// short run asks for); summaries cover the cycle only (t >= heel strike).
//
// The measured GRF is a function of time that changes fast (FP2 rises ~9 kN/s
// in loading response) and acts on a light foot: evaluated at the window's
// start t, as the knee-flexion task's loads are, it leaves each window's
// predicted accelerations biased by hundreds of rad/s^2, which Eq 17's
// proportional feedback balances only with a steady error (kinematic knee,
// 0.2 s from heel strike, kp 100: knee 2.9 deg, ankle 3.6 deg mean; 0.45 and
// 0.82 deg with the GRF scaled by 0.1). The study therefore sets
// MuscleCmcSettings::timeDependentLoadsAtWindowEnd (gait.toml: loads_at =
// "window_end"): the GRF and the prescribed motions' accelerations at t + T,
// the time Eq 17 and the muscle force lines refer to.
#include "kneesim/CmcRecorder.h"
#include "kneesim/ExternalLoadSeries.h"
#include "kneesim/ExternalLoadsFile.h"
#include "kneesim/GaitCycle.h"
#include "kneesim/GaitTask.h"
#include "kneesim/ModelOverride.h"
#include "kneesim/MuscleCmc.h"
#include "kneesim/StudyRun.h"
#include "kneesim/TrialMapping.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace kneesim {

struct GaitKnee {
    std::string name;       ///< e.g. "intact" (names its result folder)
    std::string modelFile;  ///< lower-limb model file
    /// When set, the model run instead of reading modelFile (a ModelSpec built
    /// or edited in memory, e.g. from Python); modelFile still names it.
    std::shared_ptr<const ModelSpec> model;
    std::string capacity;  ///< "constrained", "coupled" or "plain"
};

struct GaitStudy {
    std::string studyFile;
    /// Applied to every knee's model before it is built (--remove, --set:
    /// ModelOverride.h) and recorded in each knee's summary.json.
    ModelChanges modelChanges;
    /// The comparison of the knees (GaitReport.h): its report file.
    std::string reportFile;
    // [trial]
    std::string ikFile, externalLoadsFile, mappingFile;
    std::string grfFile;  ///< empty: the ExternalLoads file's <datafile>
    double lowPass_Hz = 0;
    int lowPassOrder = 4;
    double threshold_N = 20;
    // [task]
    std::vector<GaitTrackedCoordinate> tracked;
    std::vector<std::string> prescribed;
    double reserveOptimalForce_Nm = 0;
    double leadIn_s = 0;
    // [knees], in the file's `order`
    std::vector<GaitKnee> knees;
    // [subject]
    double bodyWeight_N = 0;
    // [cmc]
    MuscleCmcSettings settings;
    std::string passivePathFile;
    /// Short runs: simulate only this much of the cycle after heel strike
    /// (s; 0: all), or this fraction of it (1: all). The smaller wins.
    double duration_s = 0, cycleFraction = 1;

    const GaitKnee& knee(const std::string& name) const;  ///< InputError listing the knees
};

/// models/studies/gait.toml of the built-in models.
std::string defaultGaitStudyFile();

/// Read a gait study file (every key required, unknown keys refused; paths
/// resolved against the file's folder).
GaitStudy loadGaitStudy(const std::string& path);

/// The measured trial as one model sees it.
struct GaitTrial {
    std::string ikFile, grfFile, externalLoadsFile, mappingFile;
    GaitCycle cycle;
    TrialMapping mapping;
    ExternalLoadsFile loads;
    /// The ExternalLoads entries the model receives (model body names).
    std::vector<ExternalForceEntry> modelForces;
    /// The tracked and prescribed coordinates, mapped (Eq M1), low-passed,
    /// splined: model coordinate -> function of time (rad or m).
    std::map<std::string, std::shared_ptr<const SimTK::Function>> trajectories;
    double simulatedStart_s = 0, simulatedEnd_s = 0;  ///< what runGaitKnee simulates
};

/// Read and check the trial against `model` (its coordinate and body names):
/// every bad-input case is an InputError naming the file and the column or
/// element (GaitCycle.h, TrialMapping.h, ExternalLoadsFile.h): a GRF or IK
/// file that does not cover the simulated span, a tracked or prescribed
/// coordinate with no mapping, an ExternalLoads entry on a body the model
/// lacks, NaN, time columns that disagree, no heel strike.
GaitTrial loadGaitTrial(const GaitStudy& study, const KneeModel& model);

/// The trial's loads on the modelled leg (trial.modelForces: the ExternalLoads
/// entries on the model's bodies) added to `model` as ExternalLoadSeries, as
/// runGaitKnee applies them; per load its body and whether its force and point
/// are both in ground. Throws InputError for a frame other than ground or the
/// loaded body.
struct GaitAppliedLoad {
    ExternalLoadSeries series;
    std::string body;
    bool inGround = false;
};
std::vector<GaitAppliedLoad> addGaitTrialLoads(const GaitStudy& study, const GaitTrial& trial, KneeModel& model);

/// For a replay: the loads of the gait knee run whose summary.json this is
/// (its "study" file and the "trial" files it ran with), added to `model`.
/// Returns how many; 0 when the summary is not a gait knee's. Throws
/// InputError when its files cannot be read or do not fit the model.
int addRecordedGaitLoads(const std::string& summaryJsonFile, KneeModel& model);

/// The cycle alone (no model): for gait_cycle.json and the parent of worker
/// processes. Same checks of the GRF and ExternalLoads files.
GaitCycle findStudyGaitCycle(const GaitStudy& study);

/// The ranges a gait run can have, checked whoever filled it in (study file,
/// kneesim-gait's options, Python): duration 0 (the cycle) or 0.01-10 s after
/// heel strike, cycle fraction 0.01-1. InputError naming the field;
/// findStudyGaitCycle and runGaitKnee call it before any work.
void checkGaitStudy(const GaitStudy& study);

struct GaitKneeResult {
    std::string knee;
    GaitTrial trial;
    std::unique_ptr<KneeModel> model;
    std::unique_ptr<MuscleCmc> cmc;
    std::unique_ptr<CmcRecorder> recorder;
    double simulated_s = 0, wall_s = 0;  ///< simulated from simulatedStart_s
    StudyOutcome outcome;
    /// Distance (m) in the ground plane from the GRF's centre of pressure to
    /// the model's foot body origin, at the windows the foot is loaded: max and
    /// mean (the model's leg is not the subject's).
    double copDistanceMax_m = 0, copDistanceMean_m = 0;
};

struct GaitProgress {
    int every = 10;
    /// The model the run builds, the state at the window's end, its record, wall time so far.
    std::function<void(const KneeModel&, const SimTK::State&, const MuscleCmcWindow&, double wall_s)> report;
    /// Called after every window, e.g. a live view.
    FrameObserver frame;
};

/// Build the knee's model and the task, read the trial (InputError before any
/// window), run CMC over the simulated span. A CMC failure is recorded in the
/// result (outcome.failure), not thrown.
GaitKneeResult runGaitKnee(const GaitStudy& study, const std::string& knee, StopToken stop = {},
                           const GaitProgress& progress = {});

/// The recorder's tables, summary.json and summary.md into outDir.
void writeGaitKneeResults(const GaitStudy& study, const GaitKneeResult& result, const std::string& outDir);

/// {"foot", "heel_strike_s", "toe_off_s", "next_heel_strike_s", "threshold_N", "body_weight_N"} into `file`.
void writeGaitCycleJson(const GaitStudy& study, const GaitCycle& cycle, const std::string& file);

/// The console report of one knee (CPU breakdown as kneesim-cmc prints it, tracking over the cycle).
std::string gaitKneeConsoleReport(const GaitKneeResult& result);

}  // namespace kneesim
