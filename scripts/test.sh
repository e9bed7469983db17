#!/usr/bin/env bash
# The test command (README, CI): installs what is missing, builds, runs the unit tests.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
ctest --preset release -j2
