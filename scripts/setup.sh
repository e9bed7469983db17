#!/usr/bin/env bash
# Installs the Debian packages scarp needs, only those missing (idempotent), then configures
# and builds the release preset.  Usage: scripts/setup.sh [preset]
set -euo pipefail
cd "$(dirname "$0")/.."
pkgs=(build-essential cmake ninja-build ccache pkg-config clang libclang-rt-14-dev
      libomp-dev libtomlplusplus-dev libcli11-dev libgtest-dev libgmock-dev
      libcairo2-dev zlib1g-dev libfmt-dev python3)
scripts/apt-install-missing.sh setup "${pkgs[@]}"
preset=${1:-release}
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
