#!/usr/bin/env bash
# Installs fdaqc into a prefix (default /usr/local; FDAQC_PREFIX=DIR for another): the `fdaqc`
# command, the Python package fdaqc for /usr/bin/python3, the headers, the static libraries and
# the CMake and pkg-config packages (docs/python.md, "Installing"). Builds only what it installs,
# in build/release. Uses sudo when the prefix is not writable.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${FDAQC_PREFIX:-/usr/local}
jobs=$(nproc 2>/dev/null || echo 2)
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
targets=(fdaqc)
if cmake --build build/release --target help | grep -q '^fdaqc_python:'; then
  targets+=(fdaqc_python)
fi
cmake --build build/release -j "$jobs" --target "${targets[@]}"
SUDO=""
mkdir -p "$prefix" 2>/dev/null || true
if [ ! -w "$prefix" ] && [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO cmake --install build/release --prefix "$prefix"
echo "install: fdaqc is in $prefix/bin; python3 -c 'import fdaqc' uses $prefix/lib/python3*/dist-packages"
