#pragma once
// What the study reports share when they write summary.md / summary.json
// (KneeSim::scenarios, internal): number formatting that survives NaN, and
// the per-coordinate tracking and reserve table of a CMC run.
#include "kneesim/CmcRecorder.h"
#include "kneesim/MuscleCmc.h"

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
/// coordinate) as Markdown into `md` and as objects appended to the JSON array
/// `rows` (keys coordinate, unit, mean_abs_error, rms_error, max_abs_error,
/// rms_reserve, max_abs_reserve, reserve_unit).
inline void writeTrackingTable(const std::vector<CmcTrackingSummary>& tracking, std::ostream& md,
                               nlohmann::json& rows) {
    md << "| coordinate | mean abs error | RMS error | max abs error | RMS reserve | max abs reserve |\n"
          "|---|---|---|---|---|---|\n";
    if (!rows.is_array()) rows = nlohmann::json::array();
    for (const CmcTrackingSummary& s : tracking) {
        const char* u = s.rotational ? "deg" : "m";
        const char* f = s.rotational ? "N m" : "N";
        md << "| " << s.coordinate << " | " << s.meanAbsError << " " << u << " | " << s.rmsError << " " << u << " | "
           << s.maxAbsError << " " << u << " | " << s.rmsReserve << " " << f << " | " << s.maxAbsReserve << " " << f
           << " |\n";
        rows.push_back({{"coordinate", s.coordinate},
                        {"unit", u},
                        {"mean_abs_error", s.meanAbsError},
                        {"rms_error", s.rmsError},
                        {"max_abs_error", s.maxAbsError},
                        {"rms_reserve", s.rmsReserve},
                        {"max_abs_reserve", s.maxAbsReserve},
                        {"reserve_unit", f}});
    }
}

/// The console report of a CMC run: CPU per simulated s by step (linearize,
/// bounds, optimize, excitations, integrate), integration counts, the tracking
/// (from trackingFrom_s on), wall-s per simulated s. `label` (may be empty)
/// starts the first line.
std::string cmcConsoleReport(const std::string& label, const MuscleCmc& cmc, const CmcRecorder& recorder,
                             double simulated_s, double wall_s, double trackingFrom_s);

}  // namespace kneesim::detail
