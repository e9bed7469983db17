#!/usr/bin/env bash
# Installs the Debian packages scarp needs, only those missing (idempotent), then configures
# and builds the release preset.  Usage: scripts/setup.sh [preset]
set -euo pipefail
cd "$(dirname "$0")/.."
pkgs=(build-essential cmake ninja-build ccache pkg-config clang libclang-rt-14-dev
      libomp-dev libtomlplusplus-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
      libcairo2-dev zlib1g-dev libfmt-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
preset=${1:-release}
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
