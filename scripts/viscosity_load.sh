#!/bin/bash
# Why the critical velocity falls with the viscosity here (docs/paper_comparison.md, "Why the
# viscosity trend"): the load on a FIXED bed's surface grains under a constant jet, over two
# viscosities and a few inlet velocities, and the inlet velocity at which the higher viscosity
# puts the same load on the bed as the lower one does.
#
#   scripts/viscosity_load.sh [--out DIR] [--dx M] [--sizes "3e-3 5e-3"] [--seeds "1 2"]
#                             [--nu "4e-5 5e-5"] [--velocities "0.36 0.40 0.44 0.48"] [--at "0.40 0.45"] [--jobs N]
#
# Per bed (size D, seed S): `jeterosion bed assets/scenes/critical_velocity.toml` deposits the bed
# that critical_velocity.toml deposits with that seed and size; assets/scenes/critical_velocity_fixed.toml
# holds it fixed under a constant Poiseuille jet for 0.6 s at each (nu, U). Read from each run:
# the mean load on the three most loaded surface grains F3 (N/m), the peak surface pressure and
# wall shear (Pa), and the centreline velocity at half the nozzle height (m/s).
# Per bed and viscosity, F3 = A U^n is fitted by least squares in log-log; at each inlet velocity
# U_lo of --at, the equal-load velocity U_hi solves A_hi U_hi^n_hi = A_lo U_lo^n_lo. If the onset is
# set by the load on the top grains, U_c(nu_lo) / U_c(nu_hi) = U_lo / U_hi: compare with the
# critical velocities measured with the free grains (README, "Quick studies").
#
# Outputs in DIR (default out/viscosity_load): runs.tsv (one row per run), table.tsv (per bed:
# exponents, equal-load ratio at each --at velocity), beds/ (the deposited beds).
# Cost: ~2.5 s a run at dx 4.6e-4 m, ~18 s at 2.3e-4 m (1 thread, quiet machine); the defaults make
# 2 beds x 2 sizes x 2 viscosities x 4 velocities = 32 runs, ~1.5 min with --jobs 2 at 4.6e-4.
set -u
BIN=${BIN:-build/jeterosion}
OUT=out/viscosity_load
DX=4.6e-4
SIZES="3e-3 5e-3"
SEEDS="1 2"
NUS="4e-5 5e-5"
VELS="0.36 0.40 0.44 0.48"
AT="0.40 0.45"
JOBS=2
while [ $# -gt 0 ]; do
  case $1 in
    --out) OUT=$2; shift ;;
    --dx) DX=$2; shift ;;
    --sizes) SIZES=$2; shift ;;
    --seeds) SEEDS=$2; shift ;;
    --nu) NUS=$2; shift ;;
    --velocities) VELS=$2; shift ;;
    --at) AT=$2; shift ;;
    --jobs) JOBS=$2; shift ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    *) echo "viscosity_load.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
command -v jq >/dev/null || { echo "viscosity_load.sh: needs jq" >&2; exit 2; }
[ -x "$BIN" ] || { echo "viscosity_load.sh: no binary $BIN (build it or set BIN=)" >&2; exit 2; }
set -- $NUS
[ $# -eq 2 ] || { echo "viscosity_load.sh: --nu takes two viscosities, lower first" >&2; exit 2; }
mkdir -p "$OUT/beds" "$OUT/runs"
BEDS=$(cd "$OUT/beds" && pwd)  # absolute: the scene resolves a relative bed path from its own folder

# 1. Beds (kept when they exist).
for D in $SIZES; do
  for S in $SEEDS; do
    bed="$OUT/beds/bed_D${D}_s$S.bed"
    [ -f "$bed" ] && continue
    "$BIN" bed assets/scenes/critical_velocity.toml --set scene.seed="$S" --set grains.mean_diameter="$D" \
      --threads 1 --out "$bed" > "$OUT/beds/bed_D${D}_s$S.log" 2>&1 || { echo "viscosity_load.sh: bed D=$D seed $S failed" >&2; exit 1; }
  done
done

# 2. Runs (a finished run is kept).
JOBFILE="$OUT/jobs.$$.txt"; : > "$JOBFILE"
for D in $SIZES; do for S in $SEEDS; do for NU in $NUS; do for U in $VELS; do
  dir="$OUT/runs/D${D}_s${S}_nu${NU}_U$U"
  [ -f "$dir/summary.json" ] && jq -e '.status == "done"' "$dir/summary.json" >/dev/null && continue
  echo "$D $S $NU $U" >> "$JOBFILE"
done; done; done; done
echo "viscosity_load.sh: $(wc -l < "$JOBFILE") runs, $JOBS at a time, into $OUT/runs" >&2
run_one() {
  D=$1; S=$2; NU=$3; U=$4
  dir="$OUT/runs/D${D}_s${S}_nu${NU}_U$U"
  rm -rf "$dir"
  "$BIN" run assets/scenes/critical_velocity_fixed.toml --out "$dir" --threads 1 --quiet --no-checkpoints \
    --set obstacles.bed="$BEDS/bed_D${D}_s$S.bed" --set grains.mean_diameter="$D" --set domain.dx="$DX" \
    --set fluid.viscosity="$NU" --set inlet.velocity="$U" > "$dir.log" 2>&1 || echo "viscosity_load.sh: run $dir failed" >&2
}
export -f run_one; export OUT BIN DX BEDS
# shellcheck disable=SC2016
xargs -P "$JOBS" -L 1 bash -c 'run_one "$@"' _ < "$JOBFILE"
rm -f "$JOBFILE"

# 3. runs.tsv: one row per run.
{
  printf 'D_m\tseed\tnu_m2_per_s\tU_inlet_m_per_s\tF3_N_per_m\tpeak_pressure_Pa\tpeak_wall_shear_Pa\tu_centre_half_H_m_per_s\tF3_over_peak_pressure_m\n'
  for D in $SIZES; do for S in $SEEDS; do for NU in $NUS; do for U in $VELS; do
    dir="$OUT/runs/D${D}_s${S}_nu${NU}_U$U"
    [ -f "$dir/summary.json" ] || continue
    # columns found by name in the header (sim/simulation/analysis_flow.cpp writes the table)
    um=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
      { d = $col["h_over_H"] - 0.5; if (d < 0) d = -d; if (n == 0 || d < best) { best = d; u = $col["u_m_per_s"] }; n++ }
      END { print u }' \
      "$dir/series/impinging_centreline.csv")
    jq -r --arg D "$D" --arg S "$S" --arg nu "$NU" --arg U "$U" --arg um "$um" '.results.fixed_bed as $b |
      [$D, $S, $nu, $U, $b.top3_grain_force_N_per_m, $b.peak_pressure_Pa, $b.peak_wall_shear_Pa, $um,
       ($b.top3_grain_force_N_per_m / $b.peak_pressure_Pa)] | @tsv' "$dir/summary.json"
  done; done; done; done
} > "$OUT/runs.tsv"

# 4. table.tsv: per bed, F3 = A U^n for each viscosity and the equal-load velocity ratios.
awk -F'\t' -v nus="$NUS" -v at="$AT" '
  BEGIN { split(nus, nu, " "); na = split(at, ua, " ") }
  NR == 1 { next }
  {
    k = $1 "\t" $2; if (!(k in seen)) { seen[k] = 1; order[++nb] = k }
    v = ($3 == nu[1]) ? 1 : 2; x = log($4); y = log($5)
    n[k, v]++; sx[k, v] += x; sy[k, v] += y; sxx[k, v] += x * x; sxy[k, v] += x * y
  }
  END {
    printf "D_m\tseed\tn_at_nu_%s\tn_at_nu_%s", nu[1], nu[2]
    for (i = 1; i <= na; i++) printf "\tU_c_ratio_at_%s_m_per_s", ua[i]
    printf "\n"
    for (b = 1; b <= nb; b++) {
      k = order[b]
      if (n[k, 1] < 2 || n[k, 2] < 2) continue
      for (v = 1; v <= 2; v++) {
        m = n[k, v]; e[v] = (m * sxy[k, v] - sx[k, v] * sy[k, v]) / (m * sxx[k, v] - sx[k, v] * sx[k, v])
        a[v] = (sy[k, v] - e[v] * sx[k, v]) / m
      }
      printf "%s\t%.3f\t%.3f", k, e[1], e[2]
      for (i = 1; i <= na; i++) {
        lf = a[1] + e[1] * log(ua[i]); uh = exp((lf - a[2]) / e[2])
        printf "\t%.4f", ua[i] / uh
      }
      printf "\n"
    }
  }' "$OUT/runs.tsv" > "$OUT/table.tsv"
column -t -s $'\t' "$OUT/table.tsv"
