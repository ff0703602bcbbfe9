#include "ReportFormat.h"

namespace kneesim::detail {

std::string cmcConsoleReport(const std::string& label, const MuscleCmc& cmc, const CmcRecorder& recorder,
                             double simulated_s, double wall_s, double trackingFrom_s) {
    std::string out;
    char line[512];
    const MuscleCmcStats& st = cmc.stats();
    const double T = simulated_s > 0 ? simulated_s : 1.0;
    const double cpu =
        st.desiredAccelerations_s + st.linearize_s + st.bounds_s + st.optimize_s + st.excitations_s + st.integrate_s;
    std::snprintf(line, sizeof line,
                  "%s%swindows %d, CPU s per simulated s: %.3f in windows (linearize %.3f, bounds %.3f, optimize "
                  "%.3f, excitations %.3f, integrate %.3f)\n",
                  label.c_str(), label.empty() ? "" : ": ", st.windows, cpu / T, st.linearize_s / T, st.bounds_s / T,
                  st.optimize_s / T, st.excitations_s / T, st.integrate_s / T);
    out += line;
    std::snprintf(line, sizeof line,
                  "integration per simulated s: %.0f realizations, %.0f steps taken, %.0f attempted, %.0f error-test "
                  "failures; %.1f us CPU per realization; %.1f optimizer iterations per window, %d Ipopt fallbacks\n",
                  st.realizations / T, st.stepsTaken / T, st.stepsAttempted / T, st.errorTestFailures / T,
                  st.realizations ? 1e6 * st.integrate_s / st.realizations : 0.0,
                  st.windows ? double(st.optimizerIterations) / st.windows : 0.0, st.ipoptFallbacks);
    out += line;
    if (recorder.numWindows() > 0)
        for (const CmcTrackingSummary& x : recorder.summarize(trackingFrom_s)) {
            std::snprintf(line, sizeof line, "%-16s mean abs error %.3f %s, max %.3f; reserve RMS %.3f, max %.3f %s\n",
                          x.coordinate.c_str(), x.meanAbsError, x.rotational ? "deg" : "m", x.maxAbsError, x.rmsReserve,
                          x.maxAbsReserve, x.rotational ? "N m" : "N");
            out += line;
        }
    std::snprintf(line, sizeof line, "simulated %.3f s, wall %.1f s (%.2f wall-s per simulated s)", simulated_s, wall_s,
                  simulated_s > 0 ? wall_s / simulated_s : 0.0);
    out += line;
    return out;
}

}  // namespace kneesim::detail
