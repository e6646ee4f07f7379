#!/bin/sh
# Builds the libFuzzer targets of tests/fuzz with clang (ASan + UBSan) and runs each for a
# while on a corpus seeded from data/ and configs/ (docs/reliability.md).
#
#   scripts/fuzz.sh                 # every target, 60 s each (what CI runs)
#   FUZZ_SECONDS=3600 scripts/fuzz.sh tps manifest   # longer runs of some targets
#
# Environment: FUZZ_SECONDS (per target, default 60), FUZZ_JOBS (build jobs, default 2),
# FUZZ_BUILD (build folder, default build/fuzz). Corpora grow in $FUZZ_BUILD/corpus/<target>;
# crashes are written to $FUZZ_BUILD/crashes/<target>/ and make the script exit non-zero.
set -eu
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${FUZZ_SECONDS:-60}
JOBS=${FUZZ_JOBS:-2}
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

status=0
for t in $TARGETS; do
  mkdir -p "$BUILD/corpus/$t" "$BUILD/crashes/$t"
  echo "fuzz.sh: fuzz_$t for ${SECONDS_PER_TARGET} s"
  if ! "$BUILD/tests/fuzz/fuzz_$t" "$BUILD/corpus/$t" -max_total_time="$SECONDS_PER_TARGET" \
      -max_len=65536 -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$BUILD/crashes/$t/" \
      -print_final_stats=1 2>"$BUILD/fuzz_$t.log"; then
    echo "fuzz.sh: fuzz_$t FOUND A CRASH; see $BUILD/fuzz_$t.log and $BUILD/crashes/$t/" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$BUILD/fuzz_$t.log" || true
done
exit $status
