#pragma once
// Writing a passive flexion path and how smooth it is (kneesim-passive-path):
// passive_flexion.sto (the path's table) and roughness.md: per secondary
// coordinate, the largest residual from a local quadratic trend over 7 samples
// (3 steps either side; PassivePathRoughness.h) on the step grid (a dynamic
// sweep, sampled in time, is first resampled onto it over its flexing half).
#include "kneesim/LaxityReport.h"

#include <string>

namespace kneesim {

/// `r` as runLaxityStudy returns it with the passive test run; `options` the
/// study's (the step and maximum of the grid). outDir is created if needed;
/// files are replaced atomically.
void writePassivePathReport(const LaxitySuiteResults& r, const LaxityOptions& options, const std::string& outDir);

}  // namespace kneesim
