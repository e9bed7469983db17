#!/usr/bin/env bash
# The main job (README): installs what is missing, builds, and runs the study on an example
# (default: examples/default.toml, a reduced study at 80 g) with its HTML report.
#   scripts/run-example.sh [experiment.toml] [extra scarp run options]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release >&2
example=${1:-examples/default.toml}
shift || true
exec build/release/scarp run "$example" "$@"
