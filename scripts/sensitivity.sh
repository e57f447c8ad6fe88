#!/bin/bash
# Sensitivity of the critical jet velocity U_c (paper Section 4.2, Fig. 11) to each candidate cause
# of a difference with the paper, one cause at a time, on the reduced critical-velocity scene at the
# paper's cell size (docs/paper_comparison.md has the table, README "Paper comparison" its summary).
#
#   scripts/sensitivity.sh [--jobs N] [--out DIR] [--dx M] [--only NAME[,NAME...]] [--seeds "1 2"] [--collect]
#
# Base: assets/scenes/critical_velocity.toml at domain.dx = 2.3e-4 m (13 cells per mean diameter;
# --dx 4.6e-4 is the scene's own 6.5 cells, 8x cheaper, for more seeds),
# D = 3 mm, nu = 5e-5 m^2/s, the quick study's ramp (0.30 m/s + 0.05 m/s^2), stop at onset, frames
# off. Each case changes ONE thing from the base (table CASES below) and runs once per seed (same
# seed = same deposited bed, except where the case changes the bed itself). Every run is
# `jeterosion run ... --threads 1 --quiet --no-checkpoints` at nice 19, N at a time (default 2).
# A case whose summary.json exists is not run again (delete its folder to rerun it); --collect only
# rebuilds the tables.
#
# Outputs in DIR (default out/sensitivity):
#   runs.tsv    one row per run: U_c, first mover, its x/H, onset time, runner-up progress, steps,
#               wall and CPU time (wall and CPU are load-dependent; steps are not)
#   table.tsv   one row per case: mean and sd over the seeds of U_c, x/H and onset time, and the
#               change of U_c against the base, as the mean of the per-seed (paired) differences
#               with its standard error sd/sqrt(n), and as the difference of the means with
#               sqrt(sd_case^2/n + sd_base^2/n). With 2 seeds these are rough (1 degree of freedom).
# Cost (measured 2026-12-16, 1 thread): 86-351 CPU s a run at 13 cells per D, 4-84 s at 6.5
# cells; all cases x 2 seeds: ~20 CPU min at 6.5 cells, ~2 CPU h at 13 cells
# (docs/paper_comparison.md lists each run's steps and CPU time). The wide_* cases deposit other
# beds: compare their means, not the paired changes.
set -u
BIN=${BIN:-build/jeterosion}
SCENE=assets/scenes/critical_velocity.toml
OUT=out/sensitivity
DX=2.3e-4
JOBS=2
ONLY=
SEEDS="1 2"
COLLECT=0
while [ $# -gt 0 ]; do
  case $1 in
    --jobs) JOBS=$2; shift ;;
    --out) OUT=$2; shift ;;
    --dx) DX=$2; shift ;;
    --only) ONLY=$2; shift ;;
    --seeds) SEEDS=$2; shift ;;
    --collect) COLLECT=1 ;;
    -h|--help) sed -n '2,27p' "$0"; exit 0 ;;
    *) echo "sensitivity.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
command -v jq >/dev/null || { echo "sensitivity.sh: needs jq" >&2; exit 2; }

# The base's overrides: the paper's cell size, no frames, the quick study's protocol.
BASE_SETS="domain.dx=$DX output.frames=[] onset.stop_at_onset=true inlet.velocity=0.30 inlet.ramp=0.05 scene.duration=6.0"

# name | what changes (for the table) | overrides added to the base (space-separated key=value)
CASES='base|none (critical_velocity.toml at --dx; its kt = 3.67e4 N/m per m: the former law)|
ramp_0.02|inlet ramp 0.02 m/s^2 from 0.35 m/s (paper rate) instead of 0.05 from 0.30|inlet.velocity=0.35 inlet.ramp=0.02 scene.duration=12.0
start_0.35|inlet start 0.35 m/s instead of 0.30 (ramp 0.05 m/s^2 kept)|inlet.velocity=0.35
ramp_0.01|inlet ramp 0.01 m/s^2 from 0.35 m/s|inlet.velocity=0.35 inlet.ramp=0.01 scene.duration=20.0
ramp_0.005|inlet ramp 0.005 m/s^2 from 0.35 m/s|inlet.velocity=0.35 inlet.ramp=0.005 scene.duration=40.0
tall_box_H0.07|box 0.0897 m high: nozzle 0.07 m above the bed (the paper H) instead of 0.045 m|domain.size=[0.1196,0.0897] analysis.jet_height=0.07
law_viscous|contact law: viscous reading without the kt spring (paper reading)|grains.kt=0
law_spring|contact law: Cundall-Strack spring ks = 1.1e5 N/m per m, no kt|grains.tangential=spring grains.kt=0
threshold_0.05|onset threshold 0.05 D instead of 0.1 D|onset.threshold=0.05
hydraulic_1.0|hydraulic radius factor 1.0 instead of 0.8|grains.hydraulic_radius_factor=1.0
settle_x4|bed settle time 0.2 s instead of 0.05 s|grains.settle_time=0.2
rolling_visc_x0.1|rolling viscosity 1.1e3 instead of 1.1e4 N m s per m|grains.rolling_viscosity=1.1e3
mach_0.074|lattice speed 14 m/s instead of 10 (Mach of 0.6 m/s: 0.074 instead of 0.104)|fluid.lattice_speed=14
spring_ramp_0.02|interaction: the spring law (as law_spring) with the ramp of ramp_0.02|grains.tangential=spring grains.kt=0 inlet.velocity=0.35 inlet.ramp=0.02 scene.duration=12.0
viscous_ramp_0.02|interaction: the viscous law (as law_viscous) with the ramp of ramp_0.02|grains.kt=0 inlet.velocity=0.35 inlet.ramp=0.02 scene.duration=12.0
nu_4e-5|viscosity 4e-5 instead of 5e-5 m^2/s (the paper Fig. 11 pair)|fluid.viscosity=4e-5
tall_nu_4e-5|interaction: viscosity 4e-5 in the tall box (as tall_box_H0.07)|fluid.viscosity=4e-5 domain.size=[0.1196,0.0897] analysis.jet_height=0.07
viscous_nu_4e-5|interaction: viscosity 4e-5 with the viscous law (as law_viscous)|fluid.viscosity=4e-5 grains.kt=0
slow_nu_4e-5|interaction: viscosity 4e-5 with the ramp of ramp_0.005|fluid.viscosity=4e-5 inlet.velocity=0.35 inlet.ramp=0.005 scene.duration=40.0
settle_nu_4e-5|interaction: viscosity 4e-5 with the settle time of settle_x4|fluid.viscosity=4e-5 grains.settle_time=0.2
cap_0.25|viscous caps at 0.25 of the one-step caps in the run and in the bed deposition|grains.viscous_cap=0.25 grains.deposition_viscous_cap=0.25
cap_run_0.25|viscous caps at 0.25 in the run only (the beds of the base)|grains.viscous_cap=0.25
cap_bed_0.25|viscous caps at 0.25 in the bed deposition only (other beds, the run as the base)|grains.deposition_viscous_cap=0.25
viscous_cap_0.25|interaction: the viscous law (as law_viscous) with caps at 0.25 in the run and the deposition|grains.kt=0 grains.viscous_cap=0.25 grains.deposition_viscous_cap=0.25
viscous_cap_run_0.25|interaction: the viscous law (as law_viscous) with caps at 0.25 in the run only|grains.kt=0 grains.viscous_cap=0.25
cap_nu_4e-5|interaction: viscosity 4e-5 with caps at 0.25 (as cap_0.25)|fluid.viscosity=4e-5 grains.viscous_cap=0.25 grains.deposition_viscous_cap=0.25
wide_bed|bed and box twice as wide (0.239 m, the paper bed is 0.263 m), nozzle centred|domain.size=[0.2392,0.0644] inlet.center=0.1196
wide_nu_4e-5|interaction: viscosity 4e-5 in the wide box (as wide_bed)|fluid.viscosity=4e-5 domain.size=[0.2392,0.0644] inlet.center=0.1196'

selected() {  # is case $1 in --only (or no --only)?
  [ -z "$ONLY" ] && return 0
  case ",$ONLY," in *",$1,"*) return 0 ;; esac
  return 1
}

mkdir -p "$OUT/cases"
if [ $COLLECT = 0 ]; then
  [ -x "$BIN" ] || { echo "sensitivity.sh: no binary $BIN (build it or set BIN=)" >&2; exit 2; }
  JOBFILE="$OUT/jobs.$$.txt"; : > "$JOBFILE"
  while IFS='|' read -r name what sets; do
    selected "$name" || continue
    for s in $SEEDS; do
      dir="$OUT/cases/${name}_s$s"
      # finished runs are kept (an interrupted or failed one is run again)
      [ -f "$dir/summary.json" ] && jq -e '.status == "stopped_at_onset" or .status == "done"' "$dir/summary.json" >/dev/null && continue
      echo "$name $s${sets:+ $sets}" >> "$JOBFILE"  # no trailing blank: xargs -L would join lines
    done
  done <<< "$CASES"
  echo "sensitivity.sh: $(wc -l < "$JOBFILE") runs, $JOBS at a time, into $OUT/cases" >&2
  # One run: its overrides, CPU time from /usr/bin/time (user + system) next to summary.json.
  run_one() {
    name=$1; seed=$2; shift 2
    dir="$OUT/cases/${name}_s$seed"
    args=()
    for kv in $BASE_SETS "$@" "scene.seed=$seed"; do args+=(--set "$kv"); done
    rm -rf "$dir"; mkdir -p "$dir.log"
    /usr/bin/time -f "%U %S" -o "$dir.log/cpu_s" nice -n 19 "$BIN" run "$SCENE" --out "$dir" \
      --threads 1 --quiet --no-checkpoints "${args[@]}" > "$dir.log/stdout" 2> "$dir.log/stderr"
    echo "$?" > "$dir.log/rc"
    echo "sensitivity.sh: ${name} seed $seed exit $(cat "$dir.log/rc")" >&2
  }
  export -f run_one; export OUT BIN SCENE BASE_SETS
  # shellcheck disable=SC2016
  xargs -P "$JOBS" -L 1 bash -c 'run_one "$@"' _ < "$JOBFILE"
fi

# runs.tsv: one row per finished run.
{
  printf 'case\tseed\tstatus\tU_c_m_per_s\tfirst_mover_id\tx_over_H\tonset_time_s\trunner_up_progress\tlbm_steps\twall_s\tcpu_s\n'
  while IFS='|' read -r name what sets; do
    for s in $SEEDS; do
      f="$OUT/cases/${name}_s$s/summary.json"
      [ -f "$f" ] || continue
      cpu=NA
      [ -f "$OUT/cases/${name}_s$s.log/cpu_s" ] && cpu=$(awk 'NR==1 && NF==2 {print $1 + $2}' "$OUT/cases/${name}_s$s.log/cpu_s")
      jq -r --arg c "$name" --arg s "$s" --arg cpu "${cpu:-NA}" '
        (.results.onset.first_movers[0] // {}) as $m |
        [$c, $s, .status,
         ($m.inlet_velocity_m_per_s // "NA"), ($m.id // "NA"), ($m.x_over_H // "NA"),
         ($m.time_s // "NA"), (.results.onset.runner_up_progress // "NA"),
         (.timing.steps // "NA"), (.timing.wall_s // "NA"), $cpu] | @tsv' "$f"
    done
  done <<< "$CASES"
} > "$OUT/runs.tsv"

# table.tsv: per case, mean and sd over seeds, and the change of U_c against the base.
awk -F'\t' -v cases="$CASES" '
  function fmt(x, d) { return (x == "NA") ? "NA" : sprintf("%." d "f", x) }
  NR == 1 { next }
  $4 != "NA" {
    c = $1; n[c]++; u[c, n[c]] = $4; seedof[c, n[c]] = $2; byseed[c, $2] = $4
    su[c] += $4; sx[c] += $6; st[c] += $7; sc[c] += ($11 == "NA" ? 0 : $11)
    ids[c] = (ids[c] == "" ? $5 : ids[c] "," $5)
  }
  END {
    ncase = split(cases, lines, "\n")
    printf "case\tchange\tseeds\tU_c_mean_m_per_s\tU_c_sd_m_per_s\tfirst_mover_ids\tx_over_H_mean\tonset_time_mean_s\tcpu_mean_s\tdU_c_paired_m_per_s\tdU_c_paired_se_m_per_s\tdU_c_means_m_per_s\tdU_c_means_se_m_per_s\n"
    for (k = 1; k <= ncase; k++) {
      split(lines[k], f, "|"); c = f[1]
      if (!(c in n)) continue
      m = su[c] / n[c]; v = 0
      for (i = 1; i <= n[c]; i++) v += (u[c, i] - m) ^ 2
      s = (n[c] > 1) ? sqrt(v / (n[c] - 1)) : "NA"
      mean[c] = m; sdv[c] = s
      dp = "NA"; dpse = "NA"; dm = "NA"; dmse = "NA"
      if (c != "base" && ("base" in n)) {
        np = 0; sp = 0
        for (i = 1; i <= n[c]; i++) if ((("base", seedof[c, i]) in byseed)) {
          np++; d[np] = u[c, i] - byseed["base", seedof[c, i]]; sp += d[np]
        }
        if (np > 0) {
          dp = sp / np; v = 0
          for (i = 1; i <= np; i++) v += (d[i] - dp) ^ 2
          if (np > 1) dpse = sqrt(v / (np - 1)) / sqrt(np)
        }
        dm = m - mean["base"]
        if (s != "NA" && sdv["base"] != "NA") dmse = sqrt(s ^ 2 / n[c] + sdv["base"] ^ 2 / n["base"])
      }
      printf "%s\t%s\t%d\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n", c, f[2], n[c], fmt(m, 4), fmt(s, 4), ids[c],
        fmt(sx[c] / n[c], 3), fmt(st[c] / n[c], 3), fmt(sc[c] / n[c], 0), fmt(dp, 4), fmt(dpse, 4), fmt(dm, 4), fmt(dmse, 4)
    }
  }' "$OUT/runs.tsv" > "$OUT/table.tsv"
column -t -s "$(printf '\t')" "$OUT/table.tsv" >&2 || cat "$OUT/table.tsv" >&2
echo "sensitivity.sh: $OUT/runs.tsv, $OUT/table.tsv" >&2
