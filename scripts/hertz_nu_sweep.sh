#!/usr/bin/env bash
# The exponent ν of χ − χ_c ∝ R^ν for both contact laws (docs/validation.md, section 3): rough
# walls (scenes/default.toml), N = 128, Δ ∈ {1e-2, 1e-3}, I ∈ {3e-2, 1e-2, 3e-3, 1e-3},
# strain 0.5 + STRAIN, seeds 1..SEEDS, contact.law linear and hertz. Run files go to
# OUTDIR/LAW/ (one folder per law, so that `gouge report OUTDIR/LAW` measures θ_s from that
# law's P(x)); an existing run file is not run again. Then, per law, `gouge report` and
# `gouge fit -q chi --vs R` (ν free, χ_c profiled), and a table of the seed means of χ and R.
# Usage: scripts/hertz_nu_sweep.sh OUTDIR [SEEDS=4] [STRAIN=2] [GOUGE=build/cli/gouge]
set -euo pipefail
out=${1:?usage: scripts/hertz_nu_sweep.sh OUTDIR [SEEDS] [STRAIN] [GOUGE]}
seeds=${2:-4}
strain=${3:-2}
gouge=${4:-build/cli/gouge}
for seed in $(seq 1 "$seeds"); do
  for law in linear hertz; do
    mkdir -p "$out/$law" "$out/partial"
    for Delta in 1e-2 1e-3; do
      for I in 3e-2 1e-2 3e-3 1e-3; do
        f="$out/$law/D${Delta}_I${I}_s${seed}.h5"
        [ -f "$f" ] && continue
        nice -n 10 "$gouge" shear scenes/default.toml --out "$out/partial/$law.h5" -q \
          --set particles.n=128 --set particles.seed="$seed" --set contact.law="$law" \
          --set contact.delta="$Delta" --set drive.inertial_number="$I" \
          --set run.strain_transient=0.5 --set run.strain_measure="$strain"
        mv "$out/partial/$law.h5" "$f"
      done
    done
  done
done
# θ_s (and the rest of the comparison) per law, then ν free with χ_c profiled
for law in linear hertz; do
  "$gouge" report "$out/$law" -o "$out/report-$law" --no-plots | head -1
  grep -E ',(theta_s|alpha_chi|gamma_R),' "$out/report-$law/exponents.csv" | cut -d, -f2,8,9,10,11
  "$gouge" fit "$out/$law" -q chi --vs R | tail -2
done
# seed means ± standard error of χ and R per (law, Δ, I)
/usr/bin/python3 - "$out" <<'PY'
import glob, math, os, sys
import h5py
rows = {}
for law in ("linear", "hertz"):
    for f in sorted(glob.glob(os.path.join(sys.argv[1], law, "*.h5"))):
        D, I, _ = os.path.basename(f)[:-3].split("_")
        with h5py.File(f, "r") as h:
            s = h["summary"]
            rows.setdefault((D[1:], I[1:]), {}).setdefault(law, []).append((float(s["chi"][()]), float(s["R"][()])))
def cell(v):
    n = len(v); m = sum(v) / n
    se = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1) / n) if n > 1 else float("nan")
    return f"{m:.4g} ± {se:.2g}"
print("| Δ | I | seeds | χ linear | χ hertz | R linear | R hertz |")
print("| --- | --- | --- | --- | --- | --- | --- |")
for (D, I), r in sorted(rows.items(), key=lambda kv: (-float(kv[0][0]), -float(kv[0][1]))):
    print(f"| {D} | {I} | {len(r['linear'])} | " + " | ".join(cell([x[k] for x in r[law]]) for k in (0, 1) for law in ("linear", "hertz")) + " |")
PY
