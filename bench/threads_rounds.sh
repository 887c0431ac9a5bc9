#!/bin/sh
# Thread scaling of several gouge binaries, alternated round by round (docs/performance.md,
# "Steady rates, 2 threads against 1"): each round runs every binary with 1 and then 2
# threads on the bench scene and prints "binary rate_1thread rate_2threads" (the steady
# rate of `gouge bench`, particle-steps/s). Run from the repository root.
#   bench/threads_rounds.sh N ROUNDS BIN...
set -eu
[ $# -ge 3 ] || { echo "usage: $0 N ROUNDS BIN..." >&2; exit 2; }
N=$1; ROUNDS=$2; shift 2
run() { "$1" bench scenes/bench-le.toml --set particles.n="$2" --set run.strain_transient=0.05 \
        --set run.strain_measure=0.1 --threads "$3" 2>&1 | awk '/^ +1 /{print $3}'; }
for r in $(seq "$ROUNDS"); do
  for B in "$@"; do echo "$B $(run "$B" "$N" 1) $(run "$B" "$N" 2)"; done
done
