#pragma once
// Writing the laxity suite's results: one .sto per test (rows = load steps at
// each flexion angle), summary.json (per test and angle: displacement at each
// peak load, primary restraint) and summary.md for a person.
#include "kneesim/LaxityProtocol.h"

#include <string>
#include <vector>

namespace kneesim {

struct LaxitySuiteResults {
    std::string modelFile;
    std::vector<std::string> bundles;
    std::vector<LoadCurve> curves;            ///< all load tests, all angles
    bool ranPassive = false;
    PassiveFlexionResult passive;
    double wallSeconds = 0;
    std::vector<std::string> notes;           ///< removed/changed bundles, options
};

/// The .sto table of one load test: time = row index (load-step order), columns
/// flexion_deg, load, displacement, coupled rotation, coordinates, then each
/// bundle's component along the loaded direction and the contact's.
StoTable loadTestTable(LaxityTest test, const LaxitySuiteResults& r);

/// Write laxity_<test>.sto, passive_flexion.sto, summary.json, summary.md into
/// outDir (created if needed; every file replaced atomically).
void writeLaxityReport(const LaxitySuiteResults& r, const std::string& outDir);

/// Units of a test's load and displacement, e.g. {"N", "mm"}.
std::pair<std::string, std::string> laxityUnits(LaxityTest t);

}  // namespace kneesim
