#!/usr/bin/env bash
# Installs every Debian package fdaqc builds, tests and draws with. Idempotent: packages
# already present are skipped by apt. See docs/dependencies.md for why each one is here.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git clang-format
  libeigen3-dev libsuitesparse-dev libceres-dev libopenmesh-dev libyaml-cpp-dev catch2
  libcgal-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libpng-dev
  libcairo2-dev fonts-dejavu-core libcli11-dev nlohmann-json3-dev libfftw3-dev
  poppler-utils
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  libopenmpi-dev openmpi-bin
)
packages+=(clang libclang-rt-14-dev)  # the libFuzzer targets (scripts/fuzz.sh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
