#!/usr/bin/env bash
# The pairwise analysis across MPI ranks, end to end through the real binary (docs/scaling.md):
#   mpi_e2e.sh FDAQC MPIEXEC SCENARIO
# SCENARIO:
#   same        mpirun -n 2 (1 thread) and -n 3 (2 threads per rank) write the matrices, clusters,
#               scores, β sweep, PERMANOVA and MDS of one process byte for byte, and the same
#               pair records; provenance.json has mpi_ranks and the pairs of each rank.
#   resume      the whole job killed part-way leaves a journal; mpirun --resume finishes it to
#               the same matrices.
#   dead_rank   one rank killed (SIGKILL): the job stops with a message naming it, the folder
#               resumes (in one process) to the same matrices.
#   failed_pair pairs whose metric cannot be evaluated (area_change per face on a map that
#               leaves a flipped face) are recorded exactly as one process records them.
#   refused     a task other than analyze under mpirun -n 2 is refused with one clear error.
# Run by ctest (tests/CMakeLists.txt) with OMPI_ALLOW_RUN_AS_ROOT set, so it also runs as root.
set -uo pipefail
FDAQC=$1
MPIEXEC=$2
SCENARIO=$3
SRC=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d /tmp/fdaqc-mpi-e2e-XXXXXX)
[ -n "${KEEP_TMP:-}" ] || trap 'rm -rf "$TMP"' EXIT
MPIRUN=("$MPIEXEC" --oversubscribe --bind-to none)
fail() {
  echo "FAIL ($SCENARIO): $*" >&2
  exit 1
}

# per_class × 5 MPEG-7 silhouettes, absolute paths; a config at 64 samples (seconds per run)
# unless told otherwise.
make_config() {
  local dir=$1 per_class=$2 extra=${3:-} samples=${4:-64}
  mkdir -p "$dir"
  {
    echo "id,outline,label"
    for cls in Bone Heart apple bell fish; do
      for k in $(seq 1 "$per_class"); do
        echo "$cls-$k,$SRC/data/mpeg7/images/$cls-$k.png,$cls"
      done
    done
  } >"$dir/manifest.csv"
  cat >"$dir/run.yaml" <<EOF
task: analyze
dataset: {manifest: $dir/manifest.csv, n_samples: $samples}
mesher: {type: distmesh, params: {}}
analysis: {permutations: 99, figures: false}
$extra
EOF
}

RESULTS=(beta_sweep.csv clusters.csv scores.csv permanova.csv mds.csv)

# Every matrix and result table of $2 is byte-identical to that of $1.
same_results() {
  local ref=$1 run=$2 f n=0
  for f in "$ref"/matrices/*.csv; do
    cmp "$f" "$run/matrices/$(basename "$f")" || fail "$run: matrices/$(basename "$f") differs"
    n=$((n + 1))
  done
  [ "$n" -ge 5 ] || fail "$ref: only $n matrices"
  for f in "${RESULTS[@]}"; do
    cmp "$ref/$f" "$run/$f" || fail "$run: $f differs"
  done
}

# The journal's records without their timing, sorted: what was computed, not when.
records() {
  tail -n +2 "$1/pairs.journal.jsonl" | sed -E 's/"ms":[-0-9.e+]+,?//' | sort
}

status_of() { sed -nE 's/.*"status": "([a-z]+)".*/\1/p' "$1/provenance.json"; }

case $SCENARIO in
same)
  make_config "$TMP/in" 2
  "$FDAQC" analyze "$TMP/in/run.yaml" --threads 2 --out "$TMP/one" >"$TMP/one.log" 2>&1 ||
    fail "single process: $(tail -3 "$TMP/one.log")"
  "${MPIRUN[@]}" -n 2 "$FDAQC" analyze "$TMP/in/run.yaml" --threads 1 --out "$TMP/p2" \
    >"$TMP/p2.log" 2>&1 || fail "mpirun -n 2: $(tail -5 "$TMP/p2.log")"
  "${MPIRUN[@]}" -n 3 "$FDAQC" analyze "$TMP/in/run.yaml" --threads 2 --out "$TMP/p3" \
    >"$TMP/p3.log" 2>&1 || fail "mpirun -n 3: $(tail -5 "$TMP/p3.log")"
  for p in p2 p3; do
    same_results "$TMP/one" "$TMP/$p"
    [ "$(records "$TMP/one")" = "$(records "$TMP/$p")" ] || fail "$p: pair records differ"
    [ "$(status_of "$TMP/$p")" = success ] || fail "$p: status $(status_of "$TMP/$p")"
    # Only rank 0 writes: one run folder, one "run finished" line.
    [ "$(grep -c 'run finished' "$TMP/$p/run.log")" = 1 ] || fail "$p: run.log written twice"
  done
  grep -q '"mpi_ranks"' "$TMP/one/provenance.json" && fail "one process: mpi_ranks recorded"
  python3 - "$TMP" <<'EOF' || fail "provenance.json: mpi facts"
import json, sys
for name, ranks in (("p2", 2), ("p3", 3)):
    p = json.load(open(f"{sys.argv[1]}/{name}/provenance.json"))
    assert p["mpi_ranks"] == ranks, p
    counts = p["mpi_pairs_per_rank"]
    assert len(counts) == ranks and sum(counts) == 90, counts  # 10 shapes: 90 ordered pairs
    assert all(c > 0 for c in counts), counts  # every rank got work (9 pairs per source)
    print(name, "pairs per rank", counts)
EOF
  echo "same: mpirun -n 2 and -n 3 match one process (matrices, ${RESULTS[*]}, records)"
  ;;

resume | dead_rank)
  make_config "$TMP/in" 5 "" 200  # 25 shapes, 600 pairs at 200 samples: long enough to interrupt
  "$FDAQC" analyze "$TMP/in/run.yaml" --threads 2 --out "$TMP/one" >"$TMP/one.log" 2>&1 ||
    fail "single process: $(tail -3 "$TMP/one.log")"
  # In a session of its own: when a rank dies, mpirun signals its whole process group, which
  # must not include this script or ctest. setsid execs mpirun here (no fork), so $! is mpirun.
  setsid "${MPIRUN[@]}" -n 2 "$FDAQC" analyze "$TMP/in/run.yaml" --threads 1 --out "$TMP/job" \
    >"$TMP/job.log" 2>&1 &
  job=$!
  for _ in $(seq 1 600); do  # until some records are in (at most 60 s)
    [ "$(cat "$TMP/job/pairs.journal.jsonl" 2>/dev/null | wc -l)" -ge 40 ] && break
    sleep 0.1
  done
  kill -0 $job 2>/dev/null || fail "the job ended before it could be interrupted"
  if [ "$SCENARIO" = resume ]; then
    kill -TERM $job  # what scancel or a time limit does to the whole job
  else
    rank1=""
    for pid in $(pgrep -P $job); do
      tr '\0' '\n' <"/proc/$pid/environ" 2>/dev/null | grep -qx OMPI_COMM_WORLD_RANK=1 && rank1=$pid
    done
    [ -n "$rank1" ] || fail "rank 1 not found among the children of mpirun ($job)"
    kill -KILL "$rank1"
  fi
  wait $job
  code=$?
  [ $code -ne 0 ] || fail "the interrupted job exited with 0"
  kept=$(($(wc -l <"$TMP/job/pairs.journal.jsonl") - 1))
  [ "$kept" -ge 39 ] && [ "$kept" -lt 600 ] || fail "journal holds $kept records"
  if [ "$SCENARIO" = dead_rank ]; then
    grep -qiE "rank 1 .*(exited on signal 9|killed)" "$TMP/job.log" ||
      fail "no message naming the dead rank: $(cat "$TMP/job.log")"
    "$FDAQC" analyze "$TMP/in/run.yaml" --threads 2 --resume --out "$TMP/job" \
      >"$TMP/resume.log" 2>&1 || fail "resume: $(tail -3 "$TMP/resume.log")"
  else
    "${MPIRUN[@]}" -n 2 "$FDAQC" analyze "$TMP/in/run.yaml" --threads 1 --resume \
      --out "$TMP/job" >"$TMP/resume.log" 2>&1 || fail "resume: $(tail -5 "$TMP/resume.log")"
  fi
  grep -q "from the journal" "$TMP/job/run.log" || fail "the resume did not use the journal"
  same_results "$TMP/one" "$TMP/job"
  [ "$(records "$TMP/one")" = "$(records "$TMP/job")" ] || fail "pair records differ"
  echo "$SCENARIO: interrupted after $kept of 600 pairs (exit $code), resumed to the same results"
  ;;

failed_pair)
  # area_change with reduce: faces cannot be evaluated on a map that leaves a flipped face
  # (a non-positive face area): those pairs record the metric as missing, with the reason.
  make_config "$TMP/in" 2 "metrics:
  - {type: area_change, params: {reduce: faces}}"
  "$FDAQC" analyze "$TMP/in/run.yaml" --threads 2 --out "$TMP/one" >"$TMP/one.log" 2>&1 ||
    fail "single process: $(tail -3 "$TMP/one.log")"
  "${MPIRUN[@]}" -n 3 "$FDAQC" analyze "$TMP/in/run.yaml" --threads 1 --out "$TMP/p3" \
    >"$TMP/p3.log" 2>&1 || fail "mpirun -n 3: $(tail -5 "$TMP/p3.log")"
  failed=$(grep -c '"error":"area_change: ' "$TMP/p3/pairs.journal.jsonl")
  [ "$failed" -gt 0 ] || fail "no pair failed its metric: the scenario tests nothing"
  [ "$(records "$TMP/one")" = "$(records "$TMP/p3")" ] || fail "pair records differ"
  [ "$(grep -c 'area_change: ' "$TMP/one/pairs.csv")" = "$failed" ] || fail "pairs.csv"
  same_results "$TMP/one" "$TMP/p3"
  echo "failed_pair: $failed pairs without area_change, recorded as by one process"
  ;;

refused)
  make_config "$TMP/in" 1
  sed -i 's/^task: analyze/task: inspect/' "$TMP/in/run.yaml"
  "${MPIRUN[@]}" -n 2 "$FDAQC" run "$TMP/in/run.yaml" --out "$TMP/p2" >"$TMP/p2.log" 2>&1 &&
    fail "task inspect under mpirun -n 2 was not refused"
  grep -q "only the pairwise analysis .* runs across MPI ranks" "$TMP/p2.log" ||
    fail "no clear message: $(cat "$TMP/p2.log")"
  [ -e "$TMP/p2" ] && fail "a refused run wrote a folder"
  echo "refused: $(grep -m1 -o 'error: .*' "$TMP/p2.log")"
  ;;

*)
  echo "mpi_e2e.sh: unknown scenario '$SCENARIO'" >&2
  exit 2
  ;;
esac
