#!/usr/bin/env bash
# Set up (install missing packages, build) and run the main job on the built-in
# models: the seed's Chapter 3 laxity suite on the knee (results/laxity), the
# Chapter 4 knee-flexion task under Computed Muscle Control on the 44-muscle
# limb with the 6-dof knee (results/cmc_knee_flexion), the Chapter 4 loading
# study, elastic against inertial load (results/loading), the Chapter 5 gait
# cycle with three knees (results/gait), and the Figure 39 ligament
# sensitivity sweep (78 CMC runs, worker processes on every core;
# results/loading_sensitivity). Each writes .sto results, PNG plots,
# summary.json and summary.md. $KNEESIM_OUT changes the results root.
#   tools/run_main.sh [--no-sensitivity] [kneesim-cmc arguments, e.g. --duration 2]
# The sweep is ~130 CPU-s: measured 2.0-4.0 min with 2 workers on this
# project's shared 2-core machine (docs/results/loading_sensitivity.md); --no-sensitivity skips
# it (--sensitivity, its former switch, is still accepted).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${KNEESIM_BUILD_DIR:-$here/build}
out=${KNEESIM_OUT:-$here/results}
sensitivity=1
if [[ "${1:-}" == "--no-sensitivity" ]]; then
  sensitivity=0
  shift
elif [[ "${1:-}" == "--sensitivity" ]]; then
  shift
fi
"$here/tools/setup.sh"
"$build/scenarios/kneesim-laxity" --out "$out/laxity"
"$build/scenarios/kneesim-cmc" --out "$out/cmc_knee_flexion" "$@"
"$build/scenarios/kneesim-loading" --out "$out/loading"
summaries="$out/laxity/summary.md $out/cmc_knee_flexion/summary.md $out/loading/summary.md"
# Gait (Chapter 5): the three knees over one cycle of the built-in trial, as
# worker processes. Exit 1 (a knee's CMC failed; what was computed is in
# gait.failed) is reported, not fatal: the other knees' results are there.
gait_rc=0
"$build/scenarios/kneesim-gait" --out "$out/gait" || gait_rc=$?
gait="$out/gait"
if [[ $gait_rc == 1 ]]; then
  gait="$out/gait.failed"
  echo "gait: a knee's CMC failed; results in $gait"
elif [[ $gait_rc != 0 ]]; then
  exit "$gait_rc"
fi
for k in kinematic intact acl_deficient; do
  [[ -f "$gait/$k/summary.md" ]] && summaries="$summaries $gait/$k/summary.md"
done
if [[ $sensitivity == 1 ]]; then
  "$build/scenarios/kneesim-loading" --sensitivity --resume --out "$out/loading_sensitivity"
  summaries="$summaries $out/loading_sensitivity/sensitivity.md"
fi
echo "summaries: $summaries"
