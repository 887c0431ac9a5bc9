#!/usr/bin/env bash
# Hertz vs linear contacts at equal Δ (docs/validation.md, section 3): rough walls, N = 128,
# μ_p = 0.3, e = 0.5, Δ = 1e-3, I = 1e-2 and 1e-3, seeds 1–3; the linear law, the Hertz law
# (kt_over_kn = 0.5, both), and the Hertz law at kt_over_kn = 1/3 (its k_t then equals κ = 0.5
# times the secant stiffness F/h, the linear law's ratio). Then the table of μ, χ, R, Z, φ and
# the effective I and Δ (run-file summary mean ± error) per run, and the seed means.
# Usage: scripts/hertz_vs_linear.sh OUTDIR [GOUGE]   (~5 min of CPU on one core)
set -euo pipefail
out=${1:?usage: scripts/hertz_vs_linear.sh OUTDIR [GOUGE]}
gouge=${2:-build/cli/gouge}
mkdir -p "$out"
for I in 1e-2 1e-3; do
  for seed in 1 2 3; do
    for variant in linear hertz hertz-kt0.333; do
      f="$out/${variant}_I${I}_s${seed}.h5"
      [ -f "$f" ] && continue
      law=${variant%%-*}
      kt=0.5
      [ "$variant" = hertz-kt0.333 ] && kt=0.3333333333333333
      nice -n 10 "$gouge" shear scenes/default.toml --out "$f" -q \
        --set particles.n=128 --set particles.seed=$seed --set contact.law=$law --set contact.kt_over_kn=$kt \
        --set drive.inertial_number=$I --set run.strain_transient=1 --set run.strain_measure=6 \
        --set run.sample_every=0.01
    done
  done
done
/usr/bin/python3 - "$out" <<'PY'
import glob, math, os, sys
import h5py
keys = ["mu", "chi", "R", "Z", "phi", "I", "Delta"]
rows = {}
for f in sorted(glob.glob(os.path.join(sys.argv[1], "*.h5"))):
    variant, I, seed = os.path.basename(f)[:-3].split("_")
    with h5py.File(f, "r") as h:
        s = h["summary"]
        rows.setdefault((I[1:], variant), []).append(
            {k: (float(s[k][()]), float(s[k].attrs["error"])) for k in keys})
order = lambda kv: (-float(kv[0][0]), ["linear", "hertz", "hertz-kt0.333"].index(kv[0][1]))
print("| I (scene) | law | seed | " + " | ".join(keys) + " |")
print("| --- | --- | --- | " + " | ".join("---" for _ in keys) + " |")
for (I, v), runs in sorted(rows.items(), key=order):
    for k, r in enumerate(runs):
        print(f"| {I} | {v} | {k + 1} | " + " | ".join(f"{r[q][0]:.4g} ± {r[q][1]:.2g}" for q in keys) + " |")
print()
print("Seed means ± standard error of the mean over seeds:")
print()
print("| I (scene) | law | seeds | " + " | ".join(keys) + " |")
print("| --- | --- | --- | " + " | ".join("---" for _ in keys) + " |")
for (I, v), runs in sorted(rows.items(), key=order):
    n = len(runs)
    cells = []
    for q in keys:
        xs = [r[q][0] for r in runs]
        m = sum(xs) / n
        se = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1) / n) if n > 1 else float("nan")
        cells.append(f"{m:.4g} ± {se:.2g}")
    print(f"| {I} | {v} | {n} | " + " | ".join(cells) + " |")
PY
