#!/usr/bin/env bash
# Set up (install missing packages, build) and run the whole test suite.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${KNEESIM_BUILD_DIR:-$here/build}
"$here/tools/setup.sh"
cd "$build"
ctest --output-on-failure -j "${KNEESIM_TEST_JOBS:-$(nproc)}" --timeout 1800
