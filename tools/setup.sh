#!/usr/bin/env bash
# Install what is missing (Debian 12, as root), then configure and build kneesim.
#   KNEESIM_BUILD_DIR  build directory (default: ./build)
#   KNEESIM_JOBS       parallel build jobs (default: number of cores)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${KNEESIM_BUILD_DIR:-$here/build}
jobs=${KNEESIM_JOBS:-$(nproc)}

# Every Debian package the project, its tests and its tools need: this list is
# the one place to add one.
packages=(build-essential cmake pkg-config git
          # a compiler cache: rebuilds and fresh clones on the same machine
          # compile only what changed (CCACHE_BASEDIR below)
          ccache
          libsimbody-dev libeigen3-dev libassimp-dev coinor-libipopt-dev
          libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libpugixml-dev
          googletest libgtest-dev libbenchmark-dev
          python3-matplotlib python3-numpy
          # the independent reference of the zero-lag filter test
          # (tests/compare_zero_lag_butterworth_scipy.py)
          python3-scipy
          # the Python bindings and their pytest suite
          # (python3-dev: Python.h for the module, Development.Module in CMake)
          pybind11-dev python3-pybind11 python3-pytest python3-dev
          # the 3-D viewer's headless test (Simbody's visualizer
          # process, a virtual display, a screen grab and PNG conversion)
          xvfb x11-apps imagemagick
          # the sanitizer and fuzzer build (tools/run_sanitizer_tests.sh):
          # clang 14 and its runtimes (ASan, UBSan, libFuzzer); clang-format
          # and clang-tidy 14 for the style checks
          clang libclang-rt-14-dev clang-format clang-tidy)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "kneesim setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "kneesim setup: these Debian packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Paths below the checkout hashed relative to it: another clone of the same
  # commit (CI's fresh clone) hits the same cache entries.
  export CCACHE_BASEDIR="$here"
fi
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
cmake --build "$build" -j "$jobs"
