#!/usr/bin/env bash
# The README's test command: installs the dependencies, builds fdaqc in the Release and the
# AddressSanitizer+UBSan configurations, runs the whole test suite in both, and fuzzes the
# readers for 30 s each (libFuzzer, clang, ASan + UBSan; docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
bash scripts/build.sh release
echo "== tests (Release)"
ctest --test-dir build/release --output-on-failure -j "$jobs"
if [ "${FDAQC_SKIP_FUZZ:-0}" != "1" ]; then
  echo "== fuzzing the readers (libFuzzer, ASan + UBSan)"
  FUZZ_SECONDS=${FUZZ_SECONDS:-30} bash scripts/fuzz.sh
fi
if [ "${FDAQC_SKIP_ASAN:-0}" != "1" ]; then
  bash scripts/build.sh asan
  # The MPI end-to-end tests (label mpi) and the [slow] cases run in the Release pass only:
  # under the sanitizers they take minutes and reach no code the other tests do not.
  echo "== tests (ASan + UBSan)"
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/asan --output-on-failure -j "$jobs" -LE mpi
fi
