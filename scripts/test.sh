#!/usr/bin/env bash
# Quick start, command 2: install missing Debian packages, build everything, run the whole test suite.
# Usage: scripts/test.sh [fast]   (fast: only the ctest label `fast`, the developer's ~2 min loop;
#                                  default: every label: fast, slow, study)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --with-optional
# Under CI (the CI runner sets CI=true) a new compiler warning fails the build; elsewhere warnings
# stay warnings, so a user's other compiler version is not blocked by them.
werror=OFF
if [[ -n "${CI:-}" ]]; then werror=ON; fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DJE_WERROR="$werror" >/dev/null
cmake --build build -j"$(nproc)"
cd build
label=()
if [[ "${1:-}" == "fast" ]]; then label=(-L fast); fi
ctest --output-on-failure -j"$(nproc)" --timeout 600 "${label[@]}"
