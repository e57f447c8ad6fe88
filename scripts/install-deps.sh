#!/usr/bin/env bash
# Installs the Debian 12 packages jeterosion needs, skipping what is installed (idempotent).
# Usage: scripts/install-deps.sh [--with-optional] [--with-clang]
#   --with-optional: Open MPI and ffmpeg
#   --with-clang:    clang, its sanitizer and libFuzzer runtimes (libclang-rt-14-dev, not pulled in
#                    by clang with --no-install-recommends) and LLVM's OpenMP (libomp-dev), used by
#                    scripts/sanitize.sh and scripts/fuzz.sh
set -euo pipefail
required=(g++ cmake make pkg-config libpng-dev libosmesa6-dev libimgui-dev libstb-dev
          catch2 libtomlplusplus-dev libcli11-dev nlohmann-json3-dev)
optional=(libopenmpi-dev openmpi-bin ffmpeg)
clang=(clang libclang-rt-14-dev libomp-dev)
want=("${required[@]}")
for a in "$@"; do
  case "$a" in
    --with-optional) want+=("${optional[@]}") ;;
    --with-clang) want+=("${clang[@]}") ;;
    *) echo "install-deps: unknown option '$a'" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then echo "install-deps: all packages present"; exit 0; fi
echo "install-deps: installing ${missing[*]}"
SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
