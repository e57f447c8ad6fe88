#!/bin/bash
# Stability map of the fluid side: runs a grid of (scene kind, collision model, tau, inlet Mach)
# cases through `jeterosion run` for N jet transit times and prints a markdown table of the
# outcome, one row per case:
#   stable           exit 0, ran the whole duration
#   guard Ma         exit 3, stopped by the runtime guard at local Mach 0.35 (finite)
#   non-finite       exit 3, NaN/Inf populations (or another exit-3 diagnosis, named)
#   refused KEY      exit 2 by preflight, naming KEY (only with --preflight)
#
#   scripts/stability_map.sh [--quick] [--preflight] [--kind K] [--model M] [--transits N] [--out DIR] > table.md
#   (--kind free_jet|fixed_bed|grains, --model bgk|trt|mrt|mrt_magic: only those rows)
#   scripts/stability_map.sh --dem [--quick] [--out DIR] > dem_table.md
#
# --dem: the DEM side at the edges of the accepted ranges (stiffness, friction, restitution,
# rolling friction, grain density down to below the fluid's, fast grains, dense packings,
# grains against walls and at open sides), on the reduced moving-grain scene (below: bed
# generation, settling, then 0.1 s of the 0.6 m/s jet; 1 thread, preflight as a user gets it).
# Outcome: stable / refused KEY (exit 2; the message names the key and the value to use) /
# unstable in PHASE (exit 3; summary.json names the phase: bed generation, settling or run,
# and the failed part).
#
# Reduced domains (so that a case costs seconds, not minutes), all at dx = 4.6e-4 m and
# lattice_speed = 10 m/s (dt = 4.6e-5 s), nozzle 5 mm (11 cells, Poiseuille) in the top wall:
#   free_jet    free_jet_ci.toml        0.03 x 0.025 m (65 x 54 cells), outlets left/right/bottom
#   fixed_bed   jet_fixed_bed_ci.toml   0.04 x 0.03 m, fixed generated bed 9 mm high, open sides
#   grains      erosion_onset.toml      0.04 x 0.03 m, moving bed 9 mm high (settled 0.05 s first)
# tau is set through the viscosity: nu = (tau - 1/2) lattice_speed dx / 3; the inlet peak U
# through the Mach number Ma = sqrt(3) U / lattice_speed. One jet transit time = domain height / U.
# Without --preflight the Mach and grid-Re refusals are lifted (JETEROSION_STABILITY_MAP=1, a
# measurement-only switch of sim/units/preflight.cpp), so the map shows what happens beyond the
# acceptance region; with --preflight it shows what a user gets. Every case runs on 1 thread at
# nice 10; the cost column is the LBM steps the case ran (summary.json timing.steps), which does
# not depend on the machine's load.
set -u
BIN=${BIN:-build/jeterosion}
OUT=/tmp/jeterosion_stability
TRANSITS=2
QUICK=0
PREFLIGHT=0
DEM=0
ONLY_KIND=
ONLY_MODEL=
while [ $# -gt 0 ]; do
  case $1 in
    --quick) QUICK=1 ;;
    --dem) DEM=1 ;;
    --kind) ONLY_KIND=$2; shift ;;
    --model) ONLY_MODEL=$2; shift ;;
    --preflight) PREFLIGHT=1 ;;
    --transits) TRANSITS=$2; shift ;;
    --out) OUT=$2; shift ;;
    *) echo "usage: $0 [--quick] [--preflight] [--dem] [--kind K] [--model M] [--transits N] [--out DIR]" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$OUT"
# the key a refusal names: the first "section.key:" of the error line that is not the file
refused_key() { grep -m1 '^error:' "$1" | grep -o ' [a-z_]*\.[a-z_.0-9]*:' | grep -v '\.toml:' | head -1 | tr -d ' :'; }
C=10       # lattice_speed (m/s)
DX=4.6e-4  # m
# kind : scene file : height H (m) : overrides
KINDS=(
  "free_jet:free_jet_ci:0.025:domain.size=[0.03,0.025] inlet.center=0.015"
  "fixed_bed:jet_fixed_bed_ci:0.03:domain.size=[0.04,0.03] inlet.center=0.02 grains.bed_height=0.009 analysis.jet_height=0.021"
  "grains:erosion_onset:0.03:domain.size=[0.04,0.03] inlet.center=0.02 grains.bed_height=0.009 analysis.jet_height=0.021"
)
if [ $DEM = 1 ]; then
  # case name : overrides (space separated; values without spaces)
  CASES=(
    "reference (erosion_onset values):"
    "kn 1.1e4 (10x softer):grains.kn=1.1e4"
    "kn 3e3 (too soft for the bed's weight):grains.kn=3e3"
    "kn 1.1e7 (100x stiffer):grains.kn=1.1e7"
    "ks 0, kt 0 (no shear regularisation):grains.ks=0 grains.kt=0"
    "kt = kn (stiff tangential spring):grains.kt=1.1e5"
    "friction 0:grains.friction=0"
    "friction 1 (maximum):grains.friction=1"
    "friction 10 (above the maximum):grains.friction=10"
    "restitution 1e-4 (minimum):grains.restitution=1e-4"
    "restitution 1 (elastic):grains.restitution=1"
    "rolling friction 0:grains.rolling_friction=0"
    "rolling friction 10 (maximum):grains.rolling_friction=10"
    "density 3000:grains.density=3000"
    "density 1000 (just above the fluid):grains.density=1000"
    "density 847 (= fluid):grains.density=847"
    "density 500 (below the fluid):grains.density=500"
    "density 100:grains.density=100"
    "dt_safety 5 (minimum):grains.dt_safety=5"
    "monodisperse (dense hexagonal packing):grains.polydispersity=1"
    "polydispersity 3:grains.polydispersity=3"
    "closed sides (grains against walls):boundary.left=wall boundary.right=wall"
    "open sides, grains not held:grains.contain_at_outlets=false"
    "jet 1.4 m/s (Ma 0.24, fast grains):inlet.velocity=1.4"
    "lattice_speed 30 (grains fast rel. to none):fluid.lattice_speed=30 coupling.max_subcycles=10"
  )
  [ $QUICK = 1 ] && CASES=("${CASES[0]}" "${CASES[2]}" "${CASES[9]}" "${CASES[17]}")
  base="domain.size=[0.04,0.03] inlet.center=0.02 grains.bed_height=0.009 analysis.jet_height=0.021"
  echo "| case | outcome | phase | steps (LBM) |"
  echo "|---|---|---|---|"
  for c in "${CASES[@]}"; do
    name=${c%%:*}; ovr=${c#*:}
    sets=()
    for o in $base $ovr; do sets+=(--set "$o"); done
    dir="$OUT/dem_$(echo "$name" | tr -c 'a-zA-Z0-9.\n' _ | cut -c1-40)"
    OMP_NUM_THREADS=1 nice -n 10 "$BIN" run assets/scenes/erosion_onset.toml --out "$dir" --force --quiet --threads 1 \
      --set scene.duration=0.1 --set 'output.frames=[]' --set 'output.series=[]' --set output.every=0.1 \
      "${sets[@]}" > "$dir.log" 2>&1
    rc=$?
    steps=$(grep -o '"steps": *[0-9.e+]*' "$dir/summary.json" 2>/dev/null | head -1 | grep -o '[0-9.e+]*$')
    phase=$(grep -o '"phase": *"[^"]*"' "$dir/summary.json" 2>/dev/null | head -1 | sed 's/.*: *"//; s/"$//')
    part=$(grep -o '"failed_part": *"[^"]*"' "$dir/summary.json" 2>/dev/null | head -1 | sed 's/.*: *"//; s/"$//')
    case $rc in
      0) o="stable" ;;
      2) o="refused $(refused_key "$dir.log")" ;;
      3) o="unstable${part:+ ($part)}" ;;
      *) o="exit $rc" ;;
    esac
    echo "| $name | $o | ${phase:--} | ${steps:--} |"
  done
  exit 0
fi
MODELS="bgk trt mrt mrt_magic"
TAUS="0.502 0.51 0.52 0.54 0.6"
MACHS="0.05 0.1 0.2 0.3"
if [ $QUICK = 1 ]; then TAUS="0.52 0.6"; MACHS="0.1 0.3"; fi
[ $PREFLIGHT = 1 ] || export JETEROSION_STABILITY_MAP=1
echo "| kind | model | tau | Ma | U (m/s) | grid Re | t (s) | transits | LBM steps | outcome |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for k in "${KINDS[@]}"; do
  IFS=: read -r kind scene h ovr <<< "$k"
  [ -n "$ONLY_KIND" ] && [ "$kind" != "$ONLY_KIND" ] && continue
  sets=()
  for o in $ovr; do sets+=(--set "$o"); done
  for m in $MODELS; do for tau in $TAUS; do for ma in $MACHS; do
    [ -n "$ONLY_MODEL" ] && [ "$m" != "$ONLY_MODEL" ] && continue
    model=$m; magic=false
    [ "$m" = mrt_magic ] && { model=mrt; magic=true; }
    nu=$(awk -v t="$tau" -v c="$C" -v dx="$DX" 'BEGIN{printf "%.6g", (t-0.5)*c*dx/3}')
    u=$(awk -v m="$ma" -v c="$C" 'BEGIN{printf "%.4g", m*c/sqrt(3)}')
    dur=$(awk -v n="$TRANSITS" -v h="$h" -v u="$u" 'BEGIN{printf "%.4g", n*h/u}')
    re=$(awk -v u="$u" -v dx="$DX" -v nu="$nu" 'BEGIN{printf "%.3g", u*dx/nu}')
    dir="$OUT/${kind}_${m}_${tau}_${ma}"
    OMP_NUM_THREADS=1 nice -n 10 "$BIN" run "assets/scenes/$scene.toml" --out "$dir" --force --quiet --threads 1 \
      --set scene.duration="$dur" --set fluid.collision="$model" --set fluid.mrt_magic_sq="$magic" \
      --set fluid.viscosity="$nu" --set fluid.lattice_speed="$C" --set inlet.velocity="$u" \
      --set 'output.frames=[]' --set 'output.series=[]' --set output.every="$dur" "${sets[@]}" > "$dir.log" 2>&1
    rc=$?
    steps=$(grep -o '"steps": *[0-9.e+]*' "$dir/summary.json" 2>/dev/null | head -1 | grep -o '[0-9.e+]*$')
    case $rc in
      0) o="stable" ;;
      2) o="refused $(refused_key "$dir.log")" ;;
      3) if grep -q 'non-finite\|NaN\|nan' "$dir.log"; then o="non-finite"
         elif grep -qi 'mach' "$dir.log"; then o="guard Ma"
         elif grep -q 'DEM' "$dir.log"; then o="DEM guard"
         else o="exit 3"; fi ;;
      *) o="exit $rc" ;;
    esac
    echo "| $kind | $m | $tau | $ma | $u | $re | $dur | $TRANSITS | ${steps:--} | $o |"
  done; done; done
done
