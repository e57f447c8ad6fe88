#!/usr/bin/env bash
# Quick start, command 2: install missing Debian packages, build everything, run the whole test suite.
# Usage: scripts/test.sh [fast]   (fast: only the ctest label `fast`, the developer's ~2 min loop;
#                                  default: every label: fast, slow, study)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --with-optional
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
cd build
label=()
if [[ "${1:-}" == "fast" ]]; then label=(-L fast); fi
ctest --output-on-failure -j"$(nproc)" --timeout 600 "${label[@]}"
