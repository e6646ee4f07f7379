#!/usr/bin/env bash
# The README's main command: installs the dependencies, builds fdaqc and runs the main job on
# the shipped data: the wing clustering experiment — pairwise FDA-QC maps of the 28 shipped
# honey bee forewings (23 Austrian, 5 Spanish) with their 19 vein landmarks as hard interior
# constraints. Results go to runs/demo/ (matrices, beta sweep, clusters, PERMANOVA, MDS
# figure, resolved config).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# Only the command line (and the Python module): the tests and benchmarks are built by
# scripts/test.sh.
bash scripts/build.sh release fdaqc
# `fdaqc` on the PATH and `import fdaqc` for python3 (prefix /usr/local; FDAQC_PREFIX=DIR).
bash scripts/install.sh
# --force: running the demo again replaces runs/demo (a non-empty run folder is otherwise
# refused).
build/release/experiments/fdaqc run configs/experiments/bee_wings_analysis.yaml --threads 2 \
  --out runs/demo --force
echo "fdaqc demo: results in $(pwd)/runs/demo"
echo "fdaqc demo: the command line is $(pwd)/build/release/experiments/fdaqc, installed as ${FDAQC_PREFIX:-/usr/local}/bin/fdaqc"
