// Benchmark: the acceleration capacities of all 44 muscles on knee extension
// (one CMC window's capacity step) on the lower-limb model with the 6-dof knee,
// with the seed's knee constraints (enable on a State copy, 45 calcAcceleration
// calls) and plain.
#include "kneesim/AccelerationCapacity.h"
#include "kneesim/KneeModel.h"
#include "kneesim/ModelFile.h"

#include <benchmark/benchmark.h>

using namespace kneesim;

namespace {
struct Limb {
    KneeModel model{loadModelSpec(std::string(KNEESIM_MODEL_DIR) + "/lower_limb/lower_limb.toml")};
    AccelerationCapacity cap{model};
    SimTK::State s;
    std::vector<SimTK::UIndex> tracked;
    Limb() {
        model.holdMobilizer("pelvis");
        model.holdMobilizer("femur");
        s = model.initialState();
        s.updQ()[model.extensionQ(s)] = -0.5;
        model.system().realize(s, SimTK::Stage::Dynamics);
        tracked = {SimTK::UIndex(int(model.extensionQ(s)))};
    }
};
Limb& limb() {
    static Limb l;
    return l;
}
void run(benchmark::State& st, AccelerationCapacity::Mode mode) {
    Limb& l = limb();
    SimTK::Matrix c;
    for (auto _ : st) {
        l.cap.compute(l.s, l.tracked, mode, c);
        benchmark::DoNotOptimize(c(0, 0));
    }
    st.counters["muscles"] = l.model.getNumMuscles();
}
void BM_Capacity44Muscles_KneeConstrained(benchmark::State& st) { run(st, AccelerationCapacity::Mode::KneeConstrained); }
void BM_Capacity44Muscles_Plain(benchmark::State& st) { run(st, AccelerationCapacity::Mode::Plain); }
BENCHMARK(BM_Capacity44Muscles_KneeConstrained)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Capacity44Muscles_Plain)->Unit(benchmark::kMicrosecond);
}  // namespace
