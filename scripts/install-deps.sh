#!/usr/bin/env bash
# Installs the Debian 12 packages jeterosion needs, skipping what is installed (idempotent).
# Usage: scripts/install-deps.sh [--with-optional]   (optional: Open MPI and ffmpeg)
set -euo pipefail
required=(g++ cmake make pkg-config libpng-dev libosmesa6-dev libimgui-dev libstb-dev
          catch2 libtomlplusplus-dev libcli11-dev nlohmann-json3-dev)
optional=(libopenmpi-dev openmpi-bin ffmpeg)
want=("${required[@]}")
if [[ "${1:-}" == "--with-optional" ]]; then want+=("${optional[@]}"); fi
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
