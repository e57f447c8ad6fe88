#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (clang), and the libFuzzer
# targets of tests/fuzz/ built in the same tree (JE_FUZZ=ON; scripts/fuzz.sh runs them).
# Usage: scripts/sanitize.sh [ci|fast|build|configure]
#   fast (default): ctest label `fast` but the tests in EXCLUDE below; the vectorisation-factor
#                   check reads GCC's report and skips under clang
#   ci:             the same subset (.ci/run; it fits the CI budget, docs/testing.md)
#   build:          configure and build only
#   configure:      configure build-asan/ only (scripts/fuzz.sh then builds its two targets)
# Build: build-asan/, clang, -O1 -g, -fsanitize=address,undefined -fno-sanitize-recover=undefined
# (the first UB report fails the test). OpenMP is LLVM's libomp (clang's -fopenmp=libomp, as
# CMake's FindOpenMP picks it for clang). One LeakSanitizer suppression, with its reason, in
# scripts/lsan.supp (a leak inside Mesa's OSMesa); none for ASan or UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-fast}"
case "$mode" in fast|ci|build|configure) ;; *) echo "sanitize: unknown mode '$mode'" >&2; exit 2 ;; esac
scripts/install-deps.sh --with-clang
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" \
  -DCMAKE_CXX_FLAGS="$san" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCMAKE_EXE_LINKER_FLAGS="$san" -DJE_NATIVE=OFF -DJE_FUZZ=ON >/dev/null
if [[ "$mode" == "configure" ]]; then exit 0; fi
cmake --build build-asan -j"$(nproc)"
if [[ "$mode" == "build" ]]; then exit 0; fi

# halt_on_error: the first report fails the test; detect_leaks: LeakSanitizer is on (the default
# on x86_64 Linux, stated so it is not lost); print_stacktrace for UBSan's reports.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
# Tests left out (ctest -E regex), each with its reason:
#   mpirun: the MPI study test runs test_app under mpirun; Open MPI 4.1 (Debian 12) leaks in
#   MPI_Init/MPI_Finalize, in its own libmpi and in plugins it has unloaded by exit (reported as
#   <unknown module>, so no suppression can name them); the study itself runs under ASan in the
#   `--jobs 2` test without MPI
#   tau 0.51: 0.25 s of the erosion-onset scene at low viscosity, a physics regression (18 s
#   under ASan, the last test to finish, on the CI path); its code paths are the coupled step's,
#   which the shorter coupled tests cover under ASan
#   three DEM tests whose code runs in the other bed tests under ASan (deposition, both phases,
#   progress, damped and undamped integrate) and whose own point is not memory but determinism or
#   step counts: "bed builder is deterministic" (18 s under ASan), "a damped or stably capped
#   deposition" (14 s), "DEM stability map, fast subset" (21 s); they keep running in Release.
#   Cut for the CI budget (local fresh-clone CI 1,147 s of 1,200 on 2026-12-17)
EXCLUDE="mpirun|tau 0.51|bed builder is deterministic|a damped or stably capped deposition|DEM stability map, fast subset"
cd build-asan
ctest --output-on-failure -j"$(nproc)" --timeout 1500 -L fast -E "$EXCLUDE"
