// Benchmark: one loading-study run (LoadingStudy.h, models/studies/loading.toml)
// per condition, 0.2 s of the knee-flexion task under CMC against the elastic
// and the inertial load on the 44-muscle limb with the 6-dof knee, the way
// kneesim-loading runs it (every window sampled for the analysis, the
// recorder on). The time is the run's own wall time from the first window on
// (model building and the static start are excluded, as in the program's
// report); counters: wall-s per simulated s (the loading study's speed target: at most 1) and
// where the CPU time went (MuscleCmcStats, per simulated s).
//   kneesim_bench --benchmark_filter=LoadingRun
// The first 0.2 s start at full extension from the static solution: a little
// slower per simulated s than the settled cycle (more error-test failures).
#include "kneesim/LoadingStudy.h"

#include <benchmark/benchmark.h>

using namespace kneesim;

namespace {

constexpr double kSimulated_s = 0.2;

void run(benchmark::State& st, const char* condition) {
    LoadingStudy study = loadLoadingStudy(defaultLoadingStudyFile());
    study.flexion.duration_s = kSimulated_s;
    study.analysis.from_s = 0;  // the whole (short) run is analysed
    double wall = 0, simulated = 0;
    MuscleCmcStats stats;
    for (auto _ : st) {
        const LoadingConditionResult r = runLoadingCondition(study, condition);
        if (r.run.outcome.failed) {
            st.SkipWithError(("the run failed: " + r.run.outcome.failure.cause).c_str());
            return;
        }
        st.SetIterationTime(r.run.wall_s);
        wall += r.run.wall_s;
        simulated += r.run.simulated_s;
        const MuscleCmcStats& s = r.run.cmc->stats();
        stats.integrate_s += s.integrate_s;
        stats.linearize_s += s.linearize_s;
        stats.bounds_s += s.bounds_s;
        stats.optimize_s += s.optimize_s;
        stats.excitations_s += s.excitations_s;
        stats.desiredAccelerations_s += s.desiredAccelerations_s;
        stats.realizations += s.realizations;
        stats.errorTestFailures += s.errorTestFailures;
    }
    if (!(simulated > 0)) return;
    st.counters["wall_s_per_sim_s"] = wall / simulated;
    st.counters["cpu_integrate_per_sim_s"] = stats.integrate_s / simulated;
    st.counters["cpu_linearize_per_sim_s"] = stats.linearize_s / simulated;
    st.counters["cpu_bounds_excitations_per_sim_s"] = (stats.bounds_s + stats.excitations_s) / simulated;
    st.counters["cpu_desired_acc_per_sim_s"] = stats.desiredAccelerations_s / simulated;
    st.counters["realizations_per_sim_s"] = stats.realizations / simulated;
    st.counters["error_test_failures_per_sim_s"] = stats.errorTestFailures / simulated;
}

void BM_LoadingRun_Elastic(benchmark::State& st) {
    run(st, "elastic");
}
void BM_LoadingRun_Inertial(benchmark::State& st) {
    run(st, "inertial");
}
// A few seconds an iteration: one is a measurement (repeat with
// --benchmark_repetitions for a spread).
BENCHMARK(BM_LoadingRun_Elastic)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_LoadingRun_Inertial)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
