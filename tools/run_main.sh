#!/usr/bin/env bash
# Set up (install missing packages, build) and run the main job: the seed's
# Chapter 3 laxity suite on the built-in knee, writing .sto results, PNG plots,
# summary.json and summary.md to results/laxity (or $KNEESIM_OUT).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${KNEESIM_BUILD_DIR:-$here/build}
out=${KNEESIM_OUT:-$here/results/laxity}
"$here/tools/setup.sh"
"$build/scenarios/kneesim-laxity" --out "$out" "$@"
echo "summary: $out/summary.md"
