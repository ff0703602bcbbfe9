#pragma once
// Writing the laxity suite's results: one .sto per test (rows = load steps at
// each flexion angle), summary.json (per test and angle: displacement at each
// peak load, primary restraint, whether every step converged, and each peak
// and the coupled rotation marked "in band" / "lax" / "stiff" against its
// literature band, LaxityLiterature.h) and summary.md for a person.
// (Plots are drawn by the program layer from these files: scenarios/programs/program.)
#include "kneesim/LaxityLiterature.h"
#include "kneesim/LaxityProtocol.h"

#include <string>
#include <vector>

namespace kneesim {

struct LaxitySuiteResults {
    std::string modelFile;
    std::string studyFile;
    std::vector<std::string> removedByConditions;  ///< the study's cadaver-like removals (the ITB)
    LaxityLiterature literature;                   ///< the bands each peak is marked against
    std::vector<std::string> bundles;
    std::vector<LoadCurve> curves;  ///< all load tests, all angles
    bool ranPassive = false;
    PassiveFlexionResult passive;
    double passiveMaxFlexion_deg = 0;  ///< the peak of the passive sweep (its band's angle)
    double wallSeconds = 0;
    std::vector<std::string> notes;  ///< removed/changed bundles, options
    int runs = 0, failedRuns = 0;    ///< load curves + passive flexion, and those not ok
    StudyOutcome outcome;            ///< interrupted, or failed (every run failed)
};

/// The .sto table of one load test: time = row index (load-step order), columns
/// flexion_deg, load, displacement, coupled rotation, coordinates, then each
/// bundle's component along the loaded direction and the contact's.
StoTable loadTestTable(LaxityTest test, const LaxitySuiteResults& r);

/// Write laxity_<test>.sto, passive_flexion.sto, summary.json, summary.md into
/// outDir (created if needed; every file replaced atomically). Which folder
/// that is, and what happens to an earlier run's files, is the caller's choice.
void writeLaxityReport(const LaxitySuiteResults& r, const std::string& outDir);

/// Every peak of every load curve (and the coupled rotation at the anterior
/// peak) checked against its band, in report order: what the summary marks and
/// the tests hold to the literature file's known_outside list.
std::vector<BandCheck> laxityBandChecks(const LaxitySuiteResults& r);
/// The value a band check compares for (curve, direction): the peak
/// displacement along the load (posterior, external, valgus as positive
/// magnitudes; NaN if the peak was not reached).
double displacementAlongLoad(const LoadCurve& c, int direction);

/// Units of a test's load and displacement, e.g. {"N", "mm"}.
std::pair<std::string, std::string> laxityUnits(LaxityTest t);

}  // namespace kneesim
