#!/usr/bin/env bash
# The README's main command: installs the dependencies, builds fdaqc and runs the main job on
# the shipped data. Results go to runs/demo/ (figures, tables, the resolved config).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
build/release/experiments/fdaqc run configs/examples/bee_wings_inspect.yaml --out runs/demo
echo "fdaqc demo: results in $(pwd)/runs/demo"
