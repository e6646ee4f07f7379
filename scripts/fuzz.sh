#!/bin/sh
# Builds the libFuzzer targets of tests/fuzz with clang (ASan + UBSan) and runs each for a
# while on a corpus seeded from data/ and configs/ (docs/reliability.md).
#
#   scripts/fuzz.sh                 # the reader targets, 60 s each (what CI runs)
#   FUZZ_SECONDS=3600 scripts/fuzz.sh tps manifest   # longer runs of some targets
#   scripts/fuzz.sh run_config      # configs resolved against every plugin (builds everything)
#
# Environment: FUZZ_SECONDS (per target, default 60), FUZZ_JOBS (build jobs, default: cores),
# FUZZ_PARALLEL (targets fuzzed at once, default: cores), FUZZ_BUILD (build folder, default
# build/fuzz). Corpora grow in $FUZZ_BUILD/corpus/<target>;
# crashes are written to $FUZZ_BUILD/crashes/<target>/ and make the script exit non-zero.
set -eu
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${FUZZ_SECONDS:-60}
CORES=$(nproc 2>/dev/null || echo 2)
JOBS=${FUZZ_JOBS:-$CORES}
PARALLEL=${FUZZ_PARALLEL:-$CORES}
BUILD=${FUZZ_BUILD:-build/fuzz}
TARGETS=${*:-"tps outline_csv landmark_csv efd identifly manifest yaml_config"}

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ is needed (apt-get install clang)" >&2; exit 2; }
LAUNCHER=""
command -v ccache >/dev/null && LAUNCHER="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  $LAUNCHER -DFDAQC_BUILD_FUZZERS=ON -DFDAQC_BUILD_TESTS=OFF -DFDAQC_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$BUILD" -j "$JOBS" --target $(for t in $TARGETS; do printf 'fuzz_%s ' "$t"; done)

# Seeds: the shipped data of each kind (small files only).
seed() {  # seed TARGET FILE...
  mkdir -p "$BUILD/corpus/$1"
  shift_target=$1
  shift
  for f in "$@"; do
    [ -f "$f" ] && [ "$(wc -c <"$f")" -le 200000 ] && cp "$f" "$BUILD/corpus/$shift_target/" || true
  done
}
seed tps data/bee_wings_tps/*.TPS data/*/*.tps
seed outline_csv data/momocs/*_coords.csv data/fdasrsf_mpeg7_curves/*.csv
seed landmark_csv data/bee_wings/landmarks.csv data/momocs/*_landmark_point_idx.csv
seed efd data/*/efd*.csv data/*/*/efd*.csv
seed identifly data/bee_wings/images/*.png
seed manifest data/*/manifest*.csv data/momocs/*_manifest.csv
seed yaml_config $(find configs -name "*.yaml")
seed run_config $(find configs -name "*.yaml")

fuzz_one() {  # fuzz_one TARGET: runs it, prints its figures; non-zero on a finding
  mkdir -p "$BUILD/corpus/$1" "$BUILD/crashes/$1"
  if ! "$BUILD/tests/fuzz/fuzz_$1" "$BUILD/corpus/$1" -max_total_time="$SECONDS_PER_TARGET" \
      -max_len=65536 -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$BUILD/crashes/$1/" \
      -print_final_stats=1 2>"$BUILD/fuzz_$1.log"; then
    echo "fuzz.sh: fuzz_$1 FOUND A CRASH; see $BUILD/fuzz_$1.log and $BUILD/crashes/$1/" >&2
    return 1
  fi
  printf 'fuzz.sh: fuzz_%s: %s executions in %s s, corpus %s inputs, peak RSS %s MB\n' "$1" \
    "$(sed -n 's/^stat::number_of_executed_units: *//p' "$BUILD/fuzz_$1.log")" "$SECONDS_PER_TARGET" \
    "$(find "$BUILD/corpus/$1" -type f | wc -l)" \
    "$(sed -n 's/^stat::peak_rss_mb: *//p' "$BUILD/fuzz_$1.log")"
}

echo "fuzz.sh: $(echo $TARGETS | wc -w) targets, ${SECONDS_PER_TARGET} s each, $PARALLEL at a time"
status=0
pids=""
running=0
for t in $TARGETS; do
  fuzz_one "$t" &
  pids="$pids $!"
  running=$((running + 1))
  if [ "$running" -ge "$PARALLEL" ]; then
    for p in $pids; do wait "$p" || status=1; done
    pids=""
    running=0
  fi
done
for p in $pids; do wait "$p" || status=1; done
exit $status
