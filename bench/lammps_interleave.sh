#!/bin/sh
# gouge against LAMMPS on the Lees–Edwards bench scene, interleaved round by round
# (docs/performance.md, "gouge vs LAMMPS"): per round LAMMPS at two skins and gouge at
# N = 1000, then LAMMPS at two skins and gouge with 1 and 2 threads at N = 10 000, then gouge
# at N = 4000. LAMMPS's rate is its own "Performance:" line, gouge's the "median" line of
# `gouge bench`. Run from the repository root.
#   bench/lammps_interleave.sh GOUGE LMP WORKDIR [ROUNDS]
# WORKDIR receives the LAMMPS restarts (made on first use by validation/lammps/le_prepare.lmp).
set -eu
[ $# -ge 3 ] || { echo "usage: $0 GOUGE LMP WORKDIR [ROUNDS]" >&2; exit 2; }
G=$1; L=$2; W=$3; ROUNDS=${4:-5}
D=$(pwd)/validation/lammps
mkdir -p "$W"
for n in 1000 10000; do
  [ -f "$W/restart.le$n" ] || nice -n 10 "$L" -in $D/le_prepare.lmp -var N $n -var restartout "$W/restart.le$n" \
      -log "$W/log.prepare.$n" -screen none
done
lmp() { (cd "$W" && "$L" -in "$D/le_run.lmp" -var rfile "restart.le$1" -var N "$1" -var nbench "$2" \
        -var skin "$3" -log none | grep Performance); }
for r in $(seq "$ROUNDS"); do
  for sk in 0.28 0.4; do lmp 1000 20000 $sk; done
  "$G" bench scenes/bench-le.toml --set run.strain_transient=0.1 --set run.strain_measure=0.3 | grep median
  for sk in 0.2 0.28; do lmp 10000 3000 $sk; done
  for T in 1 2; do "$G" bench scenes/bench-le.toml --set particles.n=10000 --set run.strain_transient=0.01 \
      --set run.strain_measure=0.05 --set run.sample_every=0.005 --threads $T | grep median; done
  for T in 1 2; do "$G" bench scenes/bench-le.toml --set particles.n=4000 --set run.strain_transient=0.02 \
      --set run.strain_measure=0.1 --set run.sample_every=0.005 --threads $T | grep median; done
done
