#!/usr/bin/env bash
# Fuzzes the scene parser and `--set` with libFuzzer (tests/fuzz/: fuzz_scene, fuzz_set), built
# with ASan + UBSan in build-asan/ (scripts/sanitize.sh configure).
# Usage: scripts/fuzz.sh [seconds]   (default 60: the time for both targets together, split evenly)
# Seeds: tests/fuzz/corpus/<target>/ (edge cases and the crash regressions) and, for fuzz_scene,
# the shipped scenes; new inputs go to build-asan/fuzz/<target>/ (kept between runs, never into
# tests/), a crashing input to build-asan/fuzz/crash-* (the run then fails). A crash found: add the
# input to tests/fuzz/corpus/<target>/ with a unit test that reproduces it (see docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
total="${1:-60}"
per=$(( (total + 1) / 2 ))
scripts/sanitize.sh configure
cmake --build build-asan -j"$(nproc)" --target fuzz_scene fuzz_set
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for t in fuzz_scene fuzz_set; do
  seeds=(tests/fuzz/corpus/"${t#fuzz_}")
  if [[ "$t" == fuzz_scene ]]; then seeds+=(assets/scenes); fi
  work="build-asan/fuzz/$t"
  mkdir -p "$work"
  echo "fuzz: $t for ${per} s"
  # -timeout: one input taking 10 s is a finding (a parse is milliseconds); -max_len: above the
  # largest shipped scene (2.3 kB); one job, one process.
  if ! build-asan/tests/fuzz/$t -max_total_time="$per" -timeout=10 -max_len=8192 -print_final_stats=1 \
      -dict=tests/fuzz/scene.dict -artifact_prefix=build-asan/fuzz/ "$work" "${seeds[@]}" \
      >"build-asan/fuzz/$t.log" 2>&1; then
    status=1
    tail -n 60 "build-asan/fuzz/$t.log"
  fi
  grep -E "^#[0-9]+[[:space:]]+DONE|stat::number_of_executed_units|stat::peak_rss_mb" \
    "build-asan/fuzz/$t.log" || true
done
if ((status)); then echo "fuzz: FAILED (inputs in build-asan/fuzz/crash-*)"; else echo "fuzz: no crash"; fi
exit "$status"
