#!/usr/bin/env bash
# Configures and builds one configuration of fdaqc.
# Usage: scripts/build.sh [release|asan] [TARGET...]
# With targets (e.g. `fdaqc`), only those and what they need are built: the CLI alone is about
# a third of the whole tree (no tests, no benchmarks).
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}
shift || true
targets=("$@")
jobs=$(nproc 2>/dev/null || echo 2)
# ccache, when installed, makes a rebuild after small changes take seconds.
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
case "$kind" in
  release) cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" ;;
  asan) cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFDAQC_SANITIZE=ON \
          -DFDAQC_BUILD_BENCHMARKS=OFF "${launcher[@]}" ;;
  *) echo "usage: scripts/build.sh [release|asan] [TARGET...]" >&2; exit 1 ;;
esac
if ((${#targets[@]})); then
  cmake --build "build/$kind" -j "$jobs" --target "${targets[@]}"
else
  cmake --build "build/$kind" -j "$jobs"
fi
echo "fdaqc: built build/$kind (the command line is build/$kind/experiments/fdaqc)"
