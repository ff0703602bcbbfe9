#pragma once
// LoadingReport: the loading study's writers (LoadingStudy.h).
//   Per condition, into its own folder: the CMC tables (CmcRecorder.h; with
//   `allTables` false only tracking.sto, for sweeps), filtered_kinematics.sto
//   (time, flexion, anterior tibia translation, internal rotation, superior
//   patella translation, quadriceps mean activation: the 6 Hz filtered
//   series of Figures 34-35), helical_axes.sto (one row per helical step:
//   direction, flexion levels, axis direction and point, its femoral xy-plane
//   intersection, rotation, translation along the axis, the PT moment arm;
//   Figures 36-38), pressure_maps/ (contact pressure maps, PressureMaps.h, at
//   peak knee flexion and peak total contact force over the analysed span;
//   with allTables only), summary.json and summary.md (posture means,
//   quadriceps timing, tracking, wall-s per simulated s, the maps).
//   The comparison of two conditions (contrast minus baseline), into the
//   study's folder: summary.json and summary.md with the table
//   "seed model | seed in vivo | kneesim" (the reference values are the study
//   file's [[reference]] rows) and the checks of the seed's findings.
#include "kneesim/LoadingStudy.h"

#include <optional>
#include <string>
#include <vector>

namespace kneesim {

void writeLoadingCondition(const LoadingStudy& study, const LoadingConditionResult& result, const std::string& dir,
                           bool allTables = true);

/// One measured difference of the comparison.
struct LoadingComparisonRow {
    std::string key, quantity, unit;
    double kneesim = 0;  ///< NaN when it could not be measured
};

/// A check of a seed finding (the loading study's findings; Figure 34's timing).
struct LoadingCheck {
    std::string finding;
    bool passed = false;
    std::string measured;
};

struct LoadingComparison {
    std::string baseline, contrast;
    std::vector<LoadingComparisonRow> rows;
    std::vector<LoadingCheck> checks;
};

/// Contrast minus baseline (both analysed; otherwise rows are NaN and the
/// checks fail with the reason).
LoadingComparison compareLoading(const LoadingStudy& study, const LoadingConditionResult& baseline,
                                 const LoadingConditionResult& contrast);

/// summary.json and summary.md of the comparison into dir (atomic files);
/// `runs` gives each condition's wall and simulated time and outcome.
void writeLoadingComparison(const LoadingStudy& study, const LoadingComparison& comparison,
                            const std::vector<const LoadingConditionResult*>& runs, const std::string& dir);

/// The study's comparison of the conditions run: when `results` holds both the
/// baseline and the contrast condition, compareLoading and
/// writeLoadingComparison into dir, returning the comparison; otherwise
/// nothing is written (e.g. a --condition run of one).
std::optional<LoadingComparison> compareAndWriteLoading(const LoadingStudy& study,
                                                        const std::vector<LoadingConditionResult>& results,
                                                        const std::string& dir);

}  // namespace kneesim
