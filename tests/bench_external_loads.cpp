// Reading an OpenSim ExternalLoads .xml: the cost per ExternalForce entry stays
// flat as the file grows (the line index is built once; counting newlines from
// the start for every entry made 20 MB take 198 s). Run:
//   build/tests/kneesim_bench --benchmark_filter=ExternalLoads
// and compare the per-entry time across the sizes (Google Benchmark's
// complexity fit prints O(N)).
#include "kneesim/ExternalLoadsFile.h"

#include <benchmark/benchmark.h>

#include <string>

namespace {

std::string externalLoadsText(int entries) {
    std::string t = "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\">\n<ExternalLoads>\n<objects>\n";
    for (int i = 0; i < entries; ++i)
        t += "<ExternalForce name=\"F" + std::to_string(i) + "\">\n<applied_to_body>b" + std::to_string(i) +
             "</applied_to_body>\n<force_identifier>f_v</force_identifier>\n</ExternalForce>\n";
    return t + "</objects>\n</ExternalLoads>\n</OpenSimDocument>\n";
}

void BM_ExternalLoadsParse(benchmark::State& state) {
    const std::string text = externalLoadsText(int(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(kneesim::parseExternalLoads(text, "bench.xml"));
    state.SetComplexityN(state.range(0));
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(text.size()));
}
BENCHMARK(BM_ExternalLoadsParse)->RangeMultiplier(4)->Range(256, 16384)->Complexity();

}  // namespace
