#!/usr/bin/env bash
# Quick start, command 1: install missing Debian packages, build, run the main job (default scene)
# into out/. Idempotent. Usage: scripts/quickstart.sh [scene.toml]
set -euo pipefail
cd "$(dirname "$0")/.."
scene="${1:-assets/scenes/erosion_onset.toml}"
scripts/install-deps.sh --with-optional
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target jeterosion
name=$(sed -n 's/^name *= *"\(.*\)"/\1/p' "$scene" | head -1)
./build/jeterosion run "$scene" --out "out/$name" --force --movie
