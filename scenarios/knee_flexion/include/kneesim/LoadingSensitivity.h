#pragma once
// LoadingSensitivity: the seed's ligament sensitivity analysis (Chapter 4,
// Figure 39) on the sweep runner (SweepRunner.h): "running simulations of both
// the elastic and inertial loading conditions while sequentially varying the
// reference strain and stiffness properties of each bundle ... Ligament
// reference strains were increased by 0.01 and ligament stiffnesses was
// doubled ... The kinematics obtained from the nominal simulation was
// subtracted from those obtained in each perturbed simulation."
// Cases: per condition one nominal case and, per bundle of the study's
// [sensitivity] list, "<bundle>.reference_strain+=<increase>" and
// "<bundle>.stiffness*=<factor>" (ids "<condition>.nominal",
// "<condition>.<bundle>.reference_strain", "<condition>.<bundle>.stiffness").
// Each case folder's summary.json (LoadingReport.h) gives the extended and
// flexed posture means; the table is perturbed minus nominal.
#include "kneesim/LoadingStudy.h"
#include "kneesim/SweepRunner.h"

#include <filesystem>
#include <string>
#include <vector>

namespace kneesim {

/// The 2 x (1 + 2 x bundles) cases (78 for the seed's 19 bundles).
std::vector<SweepCase> loadingSensitivityCases(const LoadingStudy& study);

/// Check every case's overrides against the study's model (InputError naming
/// the study file and the case for an unknown bundle or field) before any run.
void checkSweepCasesAgainstModel(const LoadingStudy& study, const std::vector<SweepCase>& cases);

struct LoadingSensitivityRow {
    std::string caseId, condition, bundle, perturbation;  ///< perturbation: reference_strain or stiffness
    bool available = false;                               ///< both this case and its nominal case are complete
    /// Perturbed minus nominal: [extended, flexed] x [anterior tibia (mm),
    /// internal rotation (deg), superior patella (mm)]; NaN where a run had no
    /// sample in that posture's band (e.g. a short run).
    double change[2][3] = {{0, 0, 0}, {0, 0, 0}};
};

/// One row per perturbed case, from the case folders of a finished sweep.
std::vector<LoadingSensitivityRow> loadingSensitivityTable(const LoadingStudy& study, const SweepSummary& sweep,
                                                           const std::filesystem::path& sweepFolder);

/// sensitivity.csv (for the heat map), sensitivity.md and sensitivity.json into dir.
void writeLoadingSensitivity(const LoadingStudy& study, const std::vector<LoadingSensitivityRow>& rows,
                             const SweepSummary& sweep, int jobs, const std::filesystem::path& dir);

}  // namespace kneesim
