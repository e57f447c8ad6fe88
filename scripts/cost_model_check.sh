#!/bin/sh
# Cost model check: the predicted wall time of `jeterosion check` against the measured wall
# time of the same scene's `jeterosion run --threads 2` (whole process: bed generation,
# settling, the run, frames and plots). Prints one line per scene and the ratio measured /
# predicted; the target is within +-35 %. A benchmark, not a test: the result depends on
# the machine and its load (a shared machine disturbs it; say so when quoting figures).
# Usage: scripts/cost_model_check.sh [BUILD_DIR] [SCENE...]   (default: the quick shipped scenes)
set -eu
build=${1:-build}
[ $# -gt 0 ] && shift
exe="$build/jeterosion"
scenes=${*:-"assets/scenes/free_jet_ci.toml assets/scenes/jet_fixed_bed_ci.toml assets/scenes/erosion_onset.toml assets/scenes/grain_pile.toml assets/scenes/cylinder_benchmark.toml"}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '%-44s %12s %12s %8s\n' scene predicted_s measured_s ratio
for s in $scenes; do
  pred=$(OMP_NUM_THREADS=2 "$exe" check "$s" 2>&1 | sed -n 's/^predicted cost: \(up to \)\{0,1\}\([0-9.e+-]*\) s wall.*/\2/p')
  t0=$(date +%s.%N)
  OMP_NUM_THREADS=2 "$exe" run "$s" --threads 2 --quiet --out "$tmp/run" --force >/dev/null 2>&1 || true
  t1=$(date +%s.%N)
  meas=$(echo "$t1 - $t0" | bc -l)
  ratio=$(echo "$meas / $pred" | bc -l)
  printf '%-44s %12.3f %12.3f %8.2f\n' "$s" "$pred" "$meas" "$ratio"
done
