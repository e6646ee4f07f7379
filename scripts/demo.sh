#!/usr/bin/env bash
# The README's main command: installs the dependencies, builds fdaqc and runs the main job on
# the shipped data: the pairwise FDA-QC analysis of 40 MPEG-7 silhouettes (8 classes). Results
# go to runs/demo/ (matrices, beta sweep, clusters, PERMANOVA, MDS figure, resolved config).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
build/release/experiments/fdaqc analyze configs/examples/mpeg7_analysis.yaml --out runs/demo
echo "fdaqc demo: results in $(pwd)/runs/demo"
