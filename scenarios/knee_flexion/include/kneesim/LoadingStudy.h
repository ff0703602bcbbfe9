#pragma once
// LoadingStudy: the seed's Chapter 4 loading study (Dynamic Simulation,
// Figures 33-38) as one study (KneeSim::scenarios):
//   configuration (models/studies/loading.toml: the knee-flexion task of a
//   KneeFlexionStudy file, the conditions and their loads from a StudyLoadFile,
//   the analysis settings) -> runLoadingCondition() per condition ->
//   LoadingConditionResult (the CMC run and its LoadingAnalysis) -> writers
//   (LoadingReport.h: per-condition .sto files, the comparison summary).
// Each condition is the same CMC task with its own force elements on the
// model (e.g. the elastic torsional spring or the inertial linear law).
#include "kneesim/KneeFlexionStudy.h"
#include "kneesim/LoadingAnalysis.h"
#include "kneesim/StudyRun.h"

#include <functional>
#include <map>
#include <utility>
#include <string>
#include <vector>

namespace kneesim {

/// One loading condition: a name and the loads (names in the loads file).
struct LoadingCondition {
    std::string name;
    std::vector<std::string> linearForces, torsionSprings;
    /// The knee-flexion extreme the quadriceps peak is timed against: "extension"
    /// (minimum flexion) or "flexion" (maximum flexion).
    std::string quadricepsEvent;
    /// Where the seed puts the quadriceps peak relative to that event: -1
    /// before it, +1 after it (Figure 34).
    int expectedQuadricepsSide = 0;
};

/// The sensitivity sweep (seed Figure 39): every listed bundle perturbed one
/// at a time under every condition.
struct LoadingSensitivity {
    std::vector<std::string> bundles;
    double referenceStrainIncrease = 0.01;  ///< added to each bundle's reference strain
    double stiffnessFactor = 2;             ///< multiplies each bundle's stiffness
};

/// The thresholds the comparison checks the seed's findings against
/// (Figure 34; the study file's [findings], with the seed's wording).
struct LoadingFindings {
    /// Contrast minus baseline anterior tibia translation, flexed: within [lo, hi] (mm).
    double anteriorTibiaFlexed_mm[2] = {0, 0};
    /// Contrast minus baseline superior patella translation, flexed: above this (mm).
    double superiorPatellaFlexedAbove_mm = 0;
    /// The PT moment arm is smaller under the contrast in at least this fraction
    /// of the matched flexed helical steps (and in at least one).
    double ptMomentArmSmallerFraction = 1;
    /// "Slightly" before / after: the quadriceps peak within this many task
    /// cycles of the flexion extreme, on the seed's side.
    double quadricepsLeadMax_cycles = 0;
};

/// A figure the plot script draws and the seed's figure it redraws.
struct LoadingFigure {
    std::string file, seedFigure;
};

struct LoadingStudy {
    std::string studyFile, loadsFile;
    KneeFlexionStudy flexion;  ///< the task, CMC settings and model (no loads)
    StudyLoads loads;          ///< every load the loads file defines
    std::vector<LoadingCondition> conditions;
    LoadingAnalysisOptions analysis;
    /// The comparison's pair: differences are second minus first (the seed's
    /// inertial minus elastic).
    std::string baseline, contrast;
    LoadingSensitivity sensitivity;
    /// The seed's values beside the comparison's (key -> {seed model, in vivo}),
    /// as the study file's [[reference]] rows give them (text).
    std::map<std::string, std::pair<std::string, std::string>> reference;
    LoadingFindings findings;
    std::vector<LoadingFigure> figures;  ///< listed in the comparison's summary.md

    const LoadingCondition& condition(const std::string& name) const;  ///< InputError if absent
};

/// models/studies/loading.toml of the built-in models.
std::string defaultLoadingStudyFile();

/// Read a loading study (every key required, unknown keys refused; the
/// knee-flexion study and loads files it names are read too). InputError
/// naming the file, line and key; a condition naming a load the loads file
/// lacks names both.
LoadingStudy loadLoadingStudy(const std::string& path);

struct LoadingConditionResult {
    std::string condition;
    ModelChanges modelChanges;  ///< the changes the model was run with (the study's and the caller's)
    KneeFlexionResult run;
    LoadingAnalysis analysis;  ///< empty when the run did not reach the analysed span
    std::vector<std::string> analysisWarnings;
    /// CPU time of the CMC windows (this thread's, MuscleCmcStats: all five
    /// steps): beside wall_s, what the run costs whatever else shares the
    /// machine (wall_s / cpuInWindows_s is the share of a core it got).
    double cpuInWindows_s = 0;
};

/// Run one condition (CMC over flexion.duration_s with the condition's loads and
/// the model `changes` added to the study's), sampling every window, then analyse it.
/// InputError for bad input before any window; a CMC failure is recorded in
/// run.outcome. `progress` as KneeFlexionStudy's (every 10 windows).
LoadingConditionResult runLoadingCondition(
    const LoadingStudy& study, const std::string& condition, const ModelChanges& changes = {}, StopToken stop = {},
    const std::function<void(const SimTK::State&, const MuscleCmcWindow&, double wall_s)>& progress = {},
    const FrameObserver& frame = {});

}  // namespace kneesim
