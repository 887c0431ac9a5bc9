#!/bin/sh
# The machine's two-core capacity against a two-thread run of one gouge binary
# (docs/performance.md, set H): per round a 1-thread run, a 2-thread run, then two 1-thread
# runs side by side; prints "rate_1 rate_2threads rate_side_a rate_side_b" (steady rate of
# `gouge bench` on the bench scene, particle-steps/s). Run from the repository root.
#   bench/threads_capacity.sh BIN N ROUNDS
set -eu
[ $# -eq 3 ] || { echo "usage: $0 BIN N ROUNDS" >&2; exit 2; }
B=$1; N=$2; ROUNDS=$3
run() { "$1" bench scenes/bench-le.toml --set particles.n="$2" --set run.strain_transient=0.05 \
        --set run.strain_measure=0.1 --threads "$3" 2>&1 | awk '/^ +1 /{print $3}'; }
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
for r in $(seq "$ROUNDS"); do
  a=$(run "$B" "$N" 1); b=$(run "$B" "$N" 2)
  run "$B" "$N" 1 > "$tmp" & c=$(run "$B" "$N" 1); wait
  echo "$a $b $c $(cat "$tmp")"
done
