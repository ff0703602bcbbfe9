#!/usr/bin/env bash
# Build the project with clang 14, AddressSanitizer and UndefinedBehaviorSanitizer
# (and the libFuzzer targets) in its own folder, then run the test suite under
# them (cmake/Sanitizers.cmake; docs/usage/testing.md). Needs the packages of
# tools/setup.sh (clang, libclang-rt-14-dev).
#   KNEESIM_ASAN_BUILD_DIR  build folder (default: ./build-asan)
#   KNEESIM_JOBS            parallel build jobs (default: number of cores)
#   KNEESIM_TEST_JOBS       parallel tests (default: number of cores)
# Not run under the sanitizers: the Python data checks (py.*: no C++) and
# install.consumer (it builds a separate project with the system compiler
# against the installed libraries, which an ASan build cannot link; the normal
# suite runs it). The Python module is not built (-DKNEESIM_PYTHON=OFF): an
# ASan-built extension cannot be loaded into an uninstrumented python3.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${KNEESIM_ASAN_BUILD_DIR:-$here/build-asan}
jobs=${KNEESIM_JOBS:-$(nproc)}

launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$here"  # as tools/setup.sh: clones share cache entries
fi
start=$SECONDS
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
      -DKNEESIM_BUILD_FUZZERS=ON -DKNEESIM_BUILD_BENCHMARKS=OFF -DKNEESIM_PYTHON=OFF "${launcher[@]}"
cmake --build "$build" -j "$jobs"
echo "kneesim sanitizers: build took $((SECONDS - start)) s"

# Every error fatal and with a stack; leaks reported (LeakSanitizer). The
# suppressions (tests/sanitizers/*.supp) name third-party code only, each with
# its reason.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/tests/sanitizers/lsan.supp:print_suppressions=0}
start=$SECONDS
ctest --test-dir "$build" --output-on-failure -j "${KNEESIM_TEST_JOBS:-$(nproc)}" --timeout 3600 \
      -E '^(py\.|install\.consumer$)'
echo "kneesim sanitizers: suite took $((SECONDS - start)) s"
