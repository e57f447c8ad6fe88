#!/bin/sh
# Cost model check: for every shipped scene, the cost `jeterosion check` predicts (wall time and
# memory, app/cost_model.hpp) against what `jeterosion run --threads 2` of the same scene costs:
# the whole process's wall time, its CPU time (user + system) and its peak resident memory
# (GNU time), and the time loop alone (results.tsv wall_time_s). The issue's target is a wall time
# within +-35 % of the prediction.
#
# Durations: the paper-scale scenes (and a few long ones) run a short `scene.duration` (the column
# "duration_s"; prediction and run see the same override). The model is linear in the steps, so a
# short run checks the same per-step coefficients; its fixed costs (setup, bed, settling, frames)
# then weigh more than in the full run, which is what this check should see too.
#
# A benchmark, not a test: the figures depend on the machine and its load. On a shared machine
# the wall times are load-disturbed (the CPU time less so); quote them as such, and rerun quietly
# for a statement about the model. Calibrate first (`jeterosion bench --only cost`) to check the
# calibrated model; without a calibration the built-in coefficients are checked.
#
# Usage: scripts/cost_model_check.sh [BUILD_DIR] [SCENE[:DURATION]...]
#   default: every scene in assets/scenes/ with the durations below.
# Output: the table on stdout and as TSV in $COST_CHECK_TSV (default: cost_model_check.tsv in the
# current folder).
set -eu
build=${1:-build}
[ $# -gt 0 ] && shift
exe="$build/jeterosion"
[ -x "$exe" ] || { echo "cost_model_check: $exe not found (build the jeterosion target)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "cost_model_check: GNU time (/usr/bin/time) is needed for the peak memory" >&2; exit 2; }
d=assets/scenes
# scene:duration (empty duration: the scene's own)
default="$d/bed_small.toml: $d/bed_paper.toml:0.1 $d/grain_pile.toml: $d/free_jet_ci.toml: $d/free_jet.toml:0.2
$d/jet_fixed_bed_ci.toml: $d/jet_fixed_bed.toml:0.05 $d/erosion_onset.toml: $d/erosion_onset_paper.toml:0.06
$d/critical_velocity.toml:0.5 $d/critical_velocity_fixed.toml: $d/critical_velocity_paper.toml:0.06
$d/cylinder_benchmark.toml:10"
list=${*:-$default}
tsv=${COST_CHECK_TSV:-cost_model_check.tsv}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

field() {  # value of key $2 in the run's results.tsv $1 (one "key<TAB>value" per line)
  awk -F'\t' -v k="$2" '$1==k{print $2; exit}' "$1" 2>/dev/null || true
}
num() { printf '%.4g' "$1"; }  # bc's long fractions, shortened for the TSV
printf 'scene\tduration_s\tpredicted_wall_s\tmeasured_wall_s\twall_ratio\tloop_wall_s\tcpu_s\tpredicted_memory_MB\tpeak_rss_MB\tmemory_ratio\tstatus\n' >"$tsv"
printf '%-28s %8s | %9s %9s %6s | %9s %9s | %9s %9s %6s | %s\n' scene dur_s pred_s wall_s ratio loop_s cpu_s \
  pred_MB rss_MB ratio status
for item in $list; do
  s=${item%%:*}
  dur=${item#*:}
  [ "$dur" = "$item" ] && dur=""
  set --
  [ -n "$dur" ] && set -- --set "scene.duration=$dur"
  name=$(basename "$s" .toml)
  line=$(OMP_NUM_THREADS=2 "$exe" check "$s" "$@" 2>&1 | grep '^predicted cost:' || true)
  pred=$(echo "$line" | sed -n 's/^predicted cost: \(up to \)\{0,1\}\([0-9.e+-]*\) s wall.*/\2/p')
  pmem=$(echo "$line" | sed -n 's/.*memory \([0-9.e+-]*\) MB.*/\1/p')
  rm -rf "$tmp/run"
  status=ok
  OMP_NUM_THREADS=2 /usr/bin/time -f '%e %U %S %M' -o "$tmp/time" \
    "$exe" run "$s" "$@" --threads 2 --quiet --out "$tmp/run" --force >"$tmp/log" 2>&1 || status="exit $?"
  read -r wall user sys rss_kb <"$tmp/time" || true
  loop=$(field "$tmp/run/results.tsv" wall_time_s)
  [ -n "$loop" ] || loop=nan
  st=$(field "$tmp/run/results.tsv" status)
  [ "$status" = ok ] && [ -n "$st" ] && status=$st
  cpu=$(num "$(echo "$user + $sys" | bc -l)")
  rss=$(num "$(echo "$rss_kb / 1000" | bc -l)")
  wr=nan; mr=nan
  [ -n "$pred" ] && wr=$(num "$(echo "$wall / $pred" | bc -l)")
  [ -n "$pmem" ] && mr=$(num "$(echo "$rss / $pmem" | bc -l)")
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "${dur:-full}" "${pred:-nan}" "$wall" "$wr" "$loop" \
    "$cpu" "${pmem:-nan}" "$rss" "$mr" "$status" >>"$tsv"
  printf '%-28s %8s | %9.4g %9.4g %6s | %9.4g %9.4g | %9.4g %9.4g %6s | %s\n' "$name" "${dur:-full}" "${pred:-0}" \
    "$wall" "$wr" "$loop" "$cpu" "${pmem:-0}" "$rss" "$mr" "$status"
done
echo "(table also in $tsv; wall ratio = measured / predicted, target 0.65-1.35; memory ratio = peak RSS / predicted)"
