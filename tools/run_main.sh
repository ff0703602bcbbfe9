#!/usr/bin/env bash
# Set up (install missing packages, build) and run the main job on the built-in
# models: the seed's Chapter 3 laxity suite on the knee (results/laxity) and the
# Chapter 4 knee-flexion task under Computed Muscle Control on the 44-muscle
# limb with the 6-dof knee (results/cmc_knee_flexion). Each writes .sto results,
# PNG plots, summary.json and summary.md. $KNEESIM_OUT changes the results root;
# extra arguments go to kneesim-cmc (e.g. --duration 2).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${KNEESIM_BUILD_DIR:-$here/build}
out=${KNEESIM_OUT:-$here/results}
"$here/tools/setup.sh"
"$build/scenarios/kneesim-laxity" --out "$out/laxity"
"$build/scenarios/kneesim-cmc" --out "$out/cmc_knee_flexion" "$@"
echo "summaries: $out/laxity/summary.md $out/cmc_knee_flexion/summary.md"
