#pragma once
// What the study reports share when they write summary.md / summary.json
// (KneeSim::scenarios, internal): number formatting that survives NaN, and
// the per-coordinate tracking and reserve table of a CMC run (Report.h).
#include "kneesim/CmcRecorder.h"
#include "kneesim/MuscleCmc.h"
#include "kneesim/Report.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

namespace kneesim::detail {

/// JSON has no NaN: unmeasured values are null.
inline nlohmann::json num(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

/// A number for a Markdown table; "n/a" when not measured.
inline std::string fmt(double v, int digits = 2) {
    if (!std::isfinite(v)) return "n/a";
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}

/// The tracking table (mean / RMS / max error, RMS / max reserve per tracked
/// coordinate) into `report` under `key`: JSON row keys coordinate, unit,
/// mean_abs_error, rms_error, max_abs_error, rms_reserve, max_abs_reserve,
/// reserve_unit; errors in deg or m, reserves in N m or N (per row).
inline void addTrackingTable(Report& report, const std::string& key, const std::vector<CmcTrackingSummary>& tracking,
                             const std::string& title = "") {
    std::vector<ReportColumn> columns = {
        {"coordinate", "coordinate", "", 3},           {"unit", "unit", "", 3},
        {"mean_abs_error", "mean abs error", "", 3},   {"rms_error", "RMS error", "", 3},
        {"max_abs_error", "max abs error", "", 3},     {"rms_reserve", "RMS reserve", "", 3},
        {"max_abs_reserve", "max abs reserve", "", 3}, {"reserve_unit", "reserve unit", "", 3}};
    std::vector<std::vector<ReportCell>> rows;
    for (const CmcTrackingSummary& s : tracking)
        rows.push_back({s.coordinate, std::string(s.rotational ? "deg" : "m"), s.meanAbsError, s.rmsError,
                        s.maxAbsError, s.rmsReserve, s.maxAbsReserve, std::string(s.rotational ? "N m" : "N")});
    report.table(key, std::move(columns), std::move(rows), title);
}

/// The console report of a CMC run: CPU per simulated s by step (linearize,
/// bounds, optimize, excitations, integrate), integration counts, the tracking
/// (from trackingFrom_s on), wall-s per simulated s. `label` (may be empty)
/// starts the first line.
std::string cmcConsoleReport(const std::string& label, const MuscleCmc& cmc, const CmcRecorder& recorder,
                             double simulated_s, double wall_s, double trackingFrom_s);

}  // namespace kneesim::detail
