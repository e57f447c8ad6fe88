#!/bin/bash
# Stability map: runs a grid of (collision model, tau, inlet velocity, scene) cases through
# `jeterosion run` for N jet transit times and prints a markdown table of the outcome
# (done / refused by preflight with exit 2 / unstable with exit 3).
#   scripts/stability_map.sh [--quick] [--transits N] [--out DIR] > table.md
# tau is set through the viscosity at the scene's dx and lattice_speed:
#   tau = 3 nu / (lattice_speed dx) + 1/2  ->  nu = (tau - 1/2) lattice_speed dx / 3.
# One jet transit time = domain height / inlet velocity. Cost: one run per case
# (free_jet_ci: ~10 s per 0.4 s simulated on 2 cores); --quick runs 6 cases.
set -u
BIN=${BIN:-build/jeterosion}
OUT=/tmp/jeterosion_stability
TRANSITS=3
QUICK=0
while [ $# -gt 0 ]; do
  case $1 in
    --quick) QUICK=1 ;;
    --transits) TRANSITS=$2; shift ;;
    --out) OUT=$2; shift ;;
    *) echo "usage: $0 [--quick] [--transits N] [--out DIR]" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$OUT"
# scene: file, dx (m), lattice speed (m/s), height (m)
SCENES="free_jet_ci:4.6e-4:10:0.05"
MODELS="bgk trt mrt"
TAUS="0.515 0.53 0.56"
VELS="0.3 0.45 0.6"
if [ $QUICK = 1 ]; then MODELS="bgk trt mrt"; TAUS="0.515"; VELS="0.5 0.6"; fi
echo "| scene | model | tau | U (m/s) | grid Re | t (s) | transits | outcome |"
echo "|---|---|---|---|---|---|---|---|"
for sc in $SCENES; do
  IFS=: read -r name dx c h <<< "$sc"
  for m in $MODELS; do for tau in $TAUS; do for u in $VELS; do
    nu=$(awk -v t="$tau" -v c="$c" -v dx="$dx" 'BEGIN{printf "%.6g", (t-0.5)*c*dx/3}')
    dur=$(awk -v n="$TRANSITS" -v h="$h" -v u="$u" 'BEGIN{printf "%.4g", n*h/u}')
    re=$(awk -v u="$u" -v dx="$dx" -v nu="$nu" 'BEGIN{printf "%.3g", u*dx/nu}')
    dir="$OUT/${name}_${m}_${tau}_${u}"
    OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} "$BIN" run "assets/scenes/$name.toml" --out "$dir" --force --quiet \
      --set scene.duration="$dur" --set fluid.collision="$m" --set fluid.viscosity="$nu" \
      --set inlet.velocity="$u" --set 'output.frames=[]' > "$dir.log" 2>&1
    rc=$?
    case $rc in 0) o="stable" ;; 2) o="refused (preflight)" ;; 3) o="unstable (exit 3)" ;; *) o="exit $rc" ;; esac
    echo "| $name | $m | $tau | $u | $re | $dur | $TRANSITS | $o |"
  done; done; done
done
