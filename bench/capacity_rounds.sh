#!/bin/sh
# Two-thread rate against the same process's two-core capacity (docs/performance.md,
# "Where the two-thread time goes"): per round BM_capacity/N of the first binary, then
# BM_threads/N/1 and /N/2 of each bench_dem_step binary, each in one process. Prints
# "binary T1 T2 capacity" (particle-steps/s); the tables give medians over rounds of
# T2/T1, T2/capacity and capacity/T1.
#   bench/capacity_rounds.sh N ROUNDS BIN...     (BIN: a build's bench/bench_dem_step)
set -eu
[ $# -ge 3 ] || { echo "usage: $0 N ROUNDS BIN..." >&2; exit 2; }
N=$1; ROUNDS=$2; shift 2
B1=$1
rate() { grep -o "particle_steps_per_s=[0-9.e+]*" | cut -d= -f2 | tr '\n' ' '; }
for r in $(seq "$ROUNDS"); do
  c=$("$B1" --benchmark_filter="BM_capacity/$N/" --benchmark_min_time=0.5 2>/dev/null | rate)
  for B in "$@"; do
    echo "$B $("$B" --benchmark_filter="BM_threads/$N/[12]/" --benchmark_min_time=0.5 2>/dev/null | rate) $c"
  done
done
