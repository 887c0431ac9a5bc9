#!/usr/bin/python3
"""Stress-ramp hysteresis loops over seeds (issue 13, docs/hysteresis.md).

Runs `gouge shear scenes/stress-loop.toml` for each case and seed below (two up-down cycles of
mu_app; the second cycle's mu_start, mu_stop are the run's /summary), and rate-controlled walls
runs at the same N, Delta, mu_p for mu(I); prints Markdown tables: mu_start, mu_stop and
Delta_mu = mu_start - mu_stop as mean +- standard error over seeds, and mu(I) with
Delta_mu_hyst = mu(I_min) - min_I mu(I).

    /usr/bin/python3 validation/hysteresis/loops.py --gouge build/cli/gouge --out runs/hysteresis --jobs 2

Run files already in --out are reused (gouge shear skips an existing run file).
"""
import argparse
import concurrent.futures as cf
import math
import os
import subprocess
import sys

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "..", "scenes", "stress-loop.toml")

# (label, --set overrides); the scene's own keys otherwise (N = 128, two cycles)
FRICTIONAL = ["stress.mu_initial=0.15", "stress.mu_max=0.45", "stress.mu_final=0.15"]
FRICTIONLESS = ["contact.mu_p=0", "stress.mu_initial=0", "stress.mu_max=0.26", "stress.mu_final=0"]


def rate(r):
    return [f"stress.rate_up={r}", f"stress.rate_down={r}"]


LOOPS = [
    ("mu_p=0.3 Delta=1e-3 rate=5e-4", FRICTIONAL + rate(5e-4), [1, 2, 3, 4]),
    ("mu_p=0.3 Delta=1e-3 rate=2e-4", FRICTIONAL + rate(2e-4), [1, 2, 3, 4]),
    ("mu_p=0.3 Delta=1e-3 rate=1e-4", FRICTIONAL + rate(1e-4), [1, 2]),
    ("mu_p=0.3 Delta=1e-4 rate=2e-4", FRICTIONAL + rate(2e-4) + ["contact.delta=1e-4"], [1, 2, 3]),
    # the same with the ramp up to 0.6 (two of the three seeds above hold 0.45 in their second cycle)
    ("mu_p=0.3 Delta=1e-4 rate=2e-4 mu_max=0.6", FRICTIONAL + rate(2e-4) + ["contact.delta=1e-4", "stress.mu_max=0.6"],
     [1, 2, 3]),
    ("mu_p=0 Delta=1e-3 rate=2e-4", FRICTIONLESS + rate(2e-4), [1, 2, 3, 4]),
]
# rate-controlled walls at the same N = 128, Delta = 1e-3, mu_p = 0.3
FLOW_I = [1e-3, 3e-3, 1e-2, 3e-2, 1e-1]
FLOW_SEEDS = [1, 2]


def tag(sets):
    return "_".join(s.replace("stress.", "").replace("contact.", "").replace("drive.", "").replace("=", "") for s in sets)


def run(gouge, out, sets, seed, scene=SCENE):
    path = os.path.join(out, f"{tag(sets)}_seed{seed}.h5")
    cmd = ["nice", "-n", "10", gouge, "shear", scene, "--out", path, "-q", "--set", f"particles.seed={seed}"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
    return path


def summary(path, name):
    with h5py.File(path) as f:
        return float(f["summary"][name][()]) if name in f["summary"] else math.nan


def event(path, kind, cycle):
    """mu_app at the event `kind` (0 start, 1 stop) of `cycle`, NaN if none (/flow_events)."""
    with h5py.File(path) as f:
        fe = f["flow_events"]
        for k, c, m in zip(fe["kind"][:], fe["cycle"][:], fe["mu_app"][:]):
            if k == kind and c == cycle:
                return float(m)
    return math.nan


def runaway(path):
    with h5py.File(path) as f:
        return int(f["flow_events"].attrs["runaway_cycles"])


def mean_sem(v):
    v = [x for x in v if not math.isnan(x)]
    if not v:
        return math.nan, math.nan, 0
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, math.nan, len(v)
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, s / math.sqrt(len(v)), len(v)


def fmt(m, e):
    return "—" if math.isnan(m) else (f"{m:.3f}" if math.isnan(e) else f"{m:.3f} ± {e:.3f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gouge", default="build/cli/gouge")
    ap.add_argument("--out", default="runs/hysteresis")
    ap.add_argument("--jobs", type=int, default=1)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    jobs = []
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        for label, sets, seeds in LOOPS:
            for seed in seeds:
                jobs.append(("loop", label, seed, ex.submit(run, a.gouge, a.out, sets, seed)))
        flow_scene = os.path.join(HERE, "..", "..", "scenes", "default.toml")
        for I in FLOW_I:
            sets = ["particles.n=128", "contact.delta=1e-3", "contact.mu_p=0.3", f"drive.inertial_number={I}",
                    "run.strain_transient=0.5", "run.strain_measure=2", "run.sample_every=0.01"]
            for seed in FLOW_SEEDS:
                jobs.append(("flow", I, seed, ex.submit(run, a.gouge, a.out, sets, seed, flow_scene)))
    print("| case | seeds | second cycle: mu_start | mu_stop | Delta_mu | no start below mu_max | "
          "first cycle: mu_start | mu_stop | runaway cycles | per seed, second cycle (mu_start / mu_stop) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for label, sets, seeds in LOOPS:
        paths = [j[3].result() for j in jobs if j[0] == "loop" and j[1] == label]
        st = [summary(p, "mu_start") for p in paths]
        sp = [summary(p, "mu_stop") for p in paths]
        dm = [summary(p, "delta_mu") for p in paths]
        ms, es, ns = mean_sem(st)
        mp, ep, npp = mean_sem(sp)
        md, ed, nd = mean_sem(dm)
        s1, e1, _ = mean_sem([event(p, 0, 0) for p in paths])
        p1, q1, _ = mean_sem([event(p, 1, 0) for p in paths])
        per = ", ".join(f"{x:.3f}/{y:.3f}" for x, y in zip(st, sp))
        print(f"| {label} | {len(paths)} | {fmt(ms, es)} | {fmt(mp, ep)} | {fmt(md, ed)} | {len(paths) - ns} | "
              f"{fmt(s1, e1)} | {fmt(p1, q1)} | {sum(runaway(p) for p in paths)} | {per} |")
    print()
    print("| I (imposed) | mu (walls, ratio of means) | I_bulk |")
    print("| --- | --- | --- |")
    mus = []
    for I in FLOW_I:
        paths = [j[3].result() for j in jobs if j[0] == "flow" and j[1] == I]
        m, e, _ = mean_sem([summary(p, "mu_wall") for p in paths])
        ib, _, _ = mean_sem([summary(p, "I_bulk") for p in paths])
        mus.append((m, e))
        print(f"| {I:g} | {fmt(m, e)} | {ib:.3g} |")
    k = min(range(len(mus)), key=lambda q: mus[q][0])
    d = mus[0][0] - mus[k][0]
    de = math.hypot(mus[0][1], mus[k][1]) if k > 0 else 0.0
    print(f"\nDelta_mu_hyst = mu(I = {FLOW_I[0]:g}) - min mu (at I = {FLOW_I[k]:g}) = {d:.3f} ± {de:.3f}")


if __name__ == "__main__":
    main()
