#!/usr/bin/env bash
# The pairwise analysis on P MPI ranks × T threads against the thread engine (docs/scaling.md):
#   benchmarks/bench_mpi.sh [--config CONFIG] [--layouts 1x2,2x1] [--fdaqc BIN] [--keep]
# Each layout PxT runs `fdaqc analyze CONFIG --threads T` (P = 1: one plain process, the thread
# engine) or `mpirun -n P fdaqc analyze CONFIG --threads T`, then checks that its matrices and
# result tables are byte-identical to those of the first layout. Prints one Markdown table:
# wall time, CPU time of every process, ms per map, core-ms per map (wall × P × T / maps: what
# one map costs a core, which must not grow with P), CPU ms per map (the same from the CPU time,
# which a shared machine does not inflate), and the parallel efficiency against the first
# layout (its wall time over this one's, at the same number of cores). The load average
# is printed with each row because the machine may be shared.
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
CONFIG=$SRC/configs/examples/kew_leaves_analysis.yaml
LAYOUTS=1x2,2x1
FDAQC=$SRC/build/release/experiments/fdaqc
KEEP=0
while [ $# -gt 0 ]; do
  case $1 in
  --config) CONFIG=$2; shift 2 ;;
  --layouts) LAYOUTS=$2; shift 2 ;;
  --fdaqc) FDAQC=$2; shift 2 ;;
  --keep) KEEP=1; shift ;;
  *) echo "bench_mpi.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$FDAQC" ] || { echo "bench_mpi.sh: no fdaqc at $FDAQC (build it first)" >&2; exit 1; }
WORK=$(mktemp -d /tmp/fdaqc-bench-mpi-XXXXXX)
[ $KEEP = 1 ] || trap 'rm -rf "$WORK"' EXIT
# Root in a container: Open MPI refuses to start without these.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

echo "config: $CONFIG"
echo
echo "| ranks × threads | engine | maps | wall s | CPU s (all processes) | ms per map | core-ms per map | CPU ms per map | parallel efficiency | pairs per rank | same results | load average at end |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---|---|---|"
ref="" ref_wall=""
IFS=, read -ra layouts <<<"$LAYOUTS"
for layout in "${layouts[@]}"; do
  P=${layout%x*}
  T=${layout#*x}
  out=$WORK/run_$layout
  if [ "$P" = 1 ]; then
    cmd=("$FDAQC" analyze "$CONFIG" --threads "$T" --out "$out")
    engine=threads
  else
    cmd=(mpirun --oversubscribe --bind-to none -n "$P" "$FDAQC" analyze "$CONFIG" --threads "$T"
      --out "$out")
    engine=MPI
  fi
  TIMEFORMAT='%R %U %S'
  times=$({ time "${cmd[@]}" >"$WORK/$layout.log" 2>&1; } 2>&1) ||
    { echo "bench_mpi.sh: $layout failed:" >&2; tail -5 "$WORK/$layout.log" >&2; exit 1; }
  read -r wall user sys <<<"$times"
  maps=$(($(wc -l <"$out/pairs.csv") - 1))
  counts=$(sed -n '/"mpi_pairs_per_rank"/,/]/p' "$out/provenance.json" | tr -d ' \n' |
    sed -E 's/.*\[([^]]*)\].*/\1/')
  [ -n "$counts" ] || counts="–"
  same="(reference)"
  if [ -n "$ref" ]; then
    same=yes
    for f in "$ref"/matrices/*.csv "$ref"/{beta_sweep,clusters,scores,permanova,mds}.csv; do
      cmp -s "$f" "$out/${f#"$ref"/}" || same="NO: ${f#"$ref"/}"
    done
  else
    ref=$out
    ref_wall=$wall
  fi
  awk -v l="$P × $T" -v e="$engine" -v m="$maps" -v w="$wall" -v u="$user" -v s="$sys" \
    -v p="$P" -v t="$T" -v rw="$ref_wall" -v c="$counts" -v same="$same" \
    -v load="$(cut -d' ' -f1-3 /proc/loadavg)" 'BEGIN {
      printf "| %s | %s | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f | %s | %s | %s |\n", l, e,
        m, w, u + s, 1e3 * w / m, 1e3 * w * p * t / m, 1e3 * (u + s) / m, rw / w, c, same, load }'
done
[ $KEEP = 1 ] && echo && echo "run folders kept in $WORK"
exit 0
