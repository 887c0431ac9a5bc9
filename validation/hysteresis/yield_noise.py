#!/usr/bin/python3
"""Yield under external noise (issue 13, docs/hysteresis.md "Yield under noise").

A packing held at mu_app = mu_c - delta_mu under random bulk forcing of amplitude V (the paper's
script V) flows above a threshold V*; the paper predicts V* = C Delta delta_mu^{1/(1+theta_s)}.

1. mu_c: rate-controlled rough walls (scenes/default.toml at N = 128, I = 1e-3, strain 0.5 + 2),
   mu_c = the mean over seeds of mu_wall (ratio of means), per Delta.
2. Yield runs: scenes/stress-loop.toml with one cycle: mu_app ramped from 0 at 1e-3 per t_0 up to
   mu_hold = mu_c - delta_mu (rounded to 1e-3), held for T = 300 t_0, then a short ramp down; the
   bulk forcing (tau_f = t_c) on from the start of the ramp. The run yielded if the mean I over the
   last 100 t_0 of the hold is above I_th = 1e-3 (or the runaway guard ended the hold).
3. Per (delta_mu, Delta, seed): V = 0 (must hold), then a bisection on the grid
   V_k = Delta * 0.05 * 2^(k/2), k = 0..12, which brackets V* to a factor sqrt 2.
   The packings' own static strength mu_s: the same preparation and unforced ramp continued to 0.6
   (the detected mu_start), per (Delta, seed).
4. Tables: the brackets per seed; V* (geometric mean of the bracket ends) per (delta_mu, Delta)
   as a geometric mean over seeds with its standard error; the fitted exponent a of
   V*/Delta = C delta_mu^a; V*(1e-4)/V*(1e-3) at each delta_mu; chi of the held packing under
   noise against V/Delta; the same fit with delta_mu_s = mu_s - mu_hold per seed; 3 T holds at the
   held end of the delta_mu = 0.05 brackets (the threshold's dependence on T); and
   `gouge theory noise --yield` beside it; how many runs the whole-hold mean I would decide the
   other way. `--hold 900` repeats the bisection with T = 900 t_0
   (own run files); `--deltas`, `--delta-mus`, `--seeds` restrict the set.

    /usr/bin/python3 validation/hysteresis/yield_noise.py --gouge build/cli/gouge --out runs/yield --jobs 2

Run files already in --out are reused (their CPU time is kept beside them in a .cpu file).
"""
import argparse
import concurrent.futures as cf
import math
import os
import subprocess
import sys
import threading

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
STRESS_SCENE = os.path.join(ROOT, "scenes", "stress-loop.toml")
FLOW_SCENE = os.path.join(ROOT, "scenes", "default.toml")

DELTAS = [1e-3, 1e-4]
DELTA_MUS = [0.02, 0.035, 0.05, 0.07, 0.1]
SEEDS = [1, 2, 3]
MU_C_SEEDS = [1, 2]
RATE_UP = 1e-3
HOLD = 300.0
WINDOW = 100.0   # the last WINDOW t_0 of the hold decide
I_TH = 1e-3
K_MAX = 12


def v_grid(delta, k):
    return 0.0 if k < 0 else delta * 0.05 * 2.0 ** (k / 2.0)


_cpu_lock = threading.Lock()
_made_now = {}  # run file -> CPU seconds, for the runs this invocation made (not reused)


def run(gouge, out, name, scene, sets):
    """Runs gouge shear once (skipped if the file exists); returns (path, CPU seconds)."""
    path = os.path.join(out, name + ".h5")
    cpu_path = path + ".cpu"
    if os.path.exists(path) and os.path.exists(cpu_path):
        with open(cpu_path) as f:
            return path, float(f.read())
    cmd = ["nice", "-n", "10", gouge, "shear", scene, "--out", path, "-q"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    _, status, ru = os.wait4(p.pid, 0)
    err = p.stderr.read()
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({p.returncode}): {err.strip()}")
    cpu = ru.ru_utime + ru.ru_stime
    with _cpu_lock, open(cpu_path, "w") as f:
        f.write(f"{cpu:.3f}\n")
        _made_now[path] = cpu
    return path, cpu


def mu_c_run(gouge, out, delta, seed):
    sets = ["particles.n=128", f"particles.seed={seed}", f"contact.delta={delta:g}", "contact.mu_p=0.3",
            "drive.inertial_number=1e-3", "run.strain_transient=0.5", "run.strain_measure=2",
            "run.sample_every=0.01"]
    return run(gouge, out, f"muc_D{delta:g}_seed{seed}", FLOW_SCENE, sets)


def strength_run(gouge, out, delta, seed):
    """The unforced ramp of the yield runs continued to 0.6: the packing's own static strength mu_s."""
    sets = [f"particles.seed={seed}", f"contact.delta={delta:g}", "stress.cycles=1", "stress.mu_initial=0",
            "stress.mu_max=0.6", f"stress.rate_up={RATE_UP:g}", "stress.hold=0", "stress.mu_final=0.5",
            "stress.rate_down=1", f"stress.I_threshold={I_TH:g}"]
    return run(gouge, out, f"strength_D{delta:g}_seed{seed}", STRESS_SCENE, sets)


def yield_sets(delta, mu_hold, V, seed):
    sets = [f"particles.seed={seed}", f"contact.delta={delta:g}", "stress.cycles=1", "stress.mu_initial=0",
            f"stress.mu_max={mu_hold:.3f}", f"stress.rate_up={RATE_UP:g}", f"stress.hold={HOLD:g}",
            f"stress.mu_final={mu_hold - 0.01:.3f}", "stress.rate_down=1", f"stress.I_threshold={I_TH:g}"]
    if V > 0:
        sets += ['forcing.mode="bulk"', f"forcing.V={V:.6g}"]
    return sets


class Outcome:
    def __init__(self, path, cpu):
        self.path, self.cpu = path, cpu
        with h5py.File(path) as f:
            ts = f["timeseries"]
            t, I, ph = ts["time"][:], ts["I"][:], ts["stress_phase"][:]
            chi = ts["chi"][:] if "chi" in ts else np.full_like(t, np.nan)
            phi = ts["phi"][:] if "phi" in ts else np.full_like(t, np.nan)
            hold = ph == 1
            th = t[hold]
            self.hold_time = float(th[-1] - th[0] + 1) if th.size else 0.0
            last = hold & (t > (th[-1] if th.size else 0) - WINDOW)
            self.I_last = float(I[last].mean()) if last.any() else math.nan
            self.chi_last = float(chi[last].mean()) if last.any() else math.nan
            self.phi_last = float(phi[last].mean()) if last.any() else math.nan
            self.strain_hold = float(I[hold].sum())  # samples every 1 t_0
            self.I_hold = float(I[hold].mean()) if hold.any() else math.nan
            self.runaway = int(f["flow_events"].attrs["runaway_cycles"])
            self.detector_start = int(f["flow_events"].attrs["started"])
        self.yielded = self.runaway > 0 or self.hold_time < HOLD - 2 or self.I_last > I_TH


def chain(gouge, out, delta, dmu, mu_hold, seed):
    """V = 0, the top of the grid, then bisection: returns {k: Outcome}, k = -1 for V = 0."""
    res = {}

    def ev(k):
        if k not in res:
            V = v_grid(delta, k)
            name = f"yield_D{delta:g}_hold{mu_hold:.3f}_V{V:.4g}_seed{seed}" + ("" if HOLD == 300 else f"_T{HOLD:g}")
            res[k] = Outcome(*run(gouge, out, name, STRESS_SCENE, yield_sets(delta, mu_hold, V, seed)))
        return res[k].yielded

    if ev(-1):
        return res  # flows without noise
    if not ev(K_MAX):
        return res  # holds at the top of the grid
    lo, hi = -1, K_MAX
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if ev(mid):
            hi = mid
        else:
            lo = mid
    return res


def bracket(res):
    """(k_lo, k_hi): the highest k that held below the lowest that yielded (None if not bracketed)."""
    ys = sorted(k for k, o in res.items() if o.yielded)
    if not ys or ys[0] == -1:
        return None
    k_hi = ys[0]
    hs = [k for k, o in res.items() if not o.yielded and k < k_hi]
    return max(hs), k_hi


def gmean_sem(logs):
    logs = [x for x in logs if not math.isnan(x)]
    n = len(logs)
    if n == 0:
        return math.nan, math.nan, 0
    m = sum(logs) / n
    s = math.sqrt(sum((x - m) ** 2 for x in logs) / (n - 1)) / math.sqrt(n) if n > 1 else math.nan
    return m, s, n


def fit_line(x, y, w):
    """Weighted least squares y = a x + b; returns a, b, sigma_a, sigma_b, chi2/dof."""
    x, y, w = map(np.asarray, (x, y, w))
    A = np.vstack([x, np.ones_like(x)]).T
    W = np.diag(w)
    cov = np.linalg.inv(A.T @ W @ A)
    a, b = cov @ A.T @ W @ y
    r = y - (a * x + b)
    dof = max(len(x) - 2, 1)
    c2 = float(r @ W @ r) / dof
    return a, b, math.sqrt(cov[0, 0]), math.sqrt(cov[1, 1]), c2


def main():
    global HOLD
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gouge", default="build/cli/gouge")
    ap.add_argument("--out", default="runs/yield")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--deltas", default=",".join(f"{d:g}" for d in DELTAS))
    ap.add_argument("--delta-mus", default=",".join(f"{d:g}" for d in DELTA_MUS))
    ap.add_argument("--seeds", default=",".join(str(s) for s in SEEDS))
    ap.add_argument("--hold", type=float, default=HOLD, help="hold time T [t_0] (default 300)")
    ap.add_argument("--no-hold-check", action="store_true", help="skip the 3 T hold runs")
    a = ap.parse_args()
    HOLD = a.hold
    hold_check = not a.no_hold_check and HOLD == 300 and 0.05 in [float(x) for x in a.delta_mus.split(",")]
    deltas = [float(x) for x in a.deltas.split(",")]
    dmus = [float(x) for x in a.delta_mus.split(",")]
    seeds = [int(x) for x in a.seeds.split(",")]
    os.makedirs(a.out, exist_ok=True)
    cpu_of = {}  # run file -> its CPU seconds: a file two stages share counts once

    # 1. mu_c per Delta
    mu_c, mu_c_err, mu_c_seeds = {}, {}, {}
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        futs = {(d, s): ex.submit(mu_c_run, a.gouge, a.out, d, s) for d in deltas for s in MU_C_SEEDS}
    for d in deltas:
        vals = []
        for s in MU_C_SEEDS:
            path, cpu = futs[(d, s)].result()
            cpu_of[path] = cpu
            with h5py.File(path) as f:
                vals.append(float(f["summary"]["mu_wall"][()]))
        m = sum(vals) / len(vals)
        e = math.sqrt(sum((v - m) ** 2 for v in vals) / (len(vals) - 1)) / math.sqrt(len(vals))
        mu_c[d], mu_c_err[d], mu_c_seeds[d] = m, e, vals

    print("## mu_c (rate-controlled walls, N = 128, I = 1e-3, strain 0.5 + 2)\n")
    print("| Delta | mu_c | per seed |\n| --- | --- | --- |")
    for d in deltas:
        print(f"| {d:g} | {mu_c[d]:.4f} ± {mu_c_err[d]:.4f} | {', '.join(f'{v:.4f}' for v in mu_c_seeds[d])} |")

    # the packings' own static strength (the same preparation and ramp, no noise)
    mu_s = {}
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        futs = {(d, s): ex.submit(strength_run, a.gouge, a.out, d, s) for d in deltas for s in seeds}
    for (d, s), fu in futs.items():
        path, cpu = fu.result()
        cpu_of[path] = cpu
        with h5py.File(path) as f:
            mu_s[(d, s)] = float(f["summary"]["mu_start"][()]) if "mu_start" in f["summary"] else math.nan
    print(f"\n## Static strength mu_s of the held packings (unforced ramp at {RATE_UP:g} per t_0 from 0 to 0.6)\n")
    print("| Delta | mu_s per seed | mean |\n| --- | --- | --- |")
    for d in deltas:
        v = [mu_s[(d, s)] for s in seeds]
        m, e, n = gmean_sem(v)
        print(f"| {d:g} | {', '.join(f'{x:.3f}' for x in v)} | {m:.3f} ± {e:.3f} |")

    # 2-3. the chains
    holds = {(d, dm): round(mu_c[d] - dm, 3) for d in deltas for dm in dmus}
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        futs = {(d, dm, s): ex.submit(chain, a.gouge, a.out, d, dm, holds[(d, dm)], s)
                for d in deltas for dm in dmus for s in seeds}
        results = {k: f.result() for k, f in futs.items()}
    for res in results.values():
        cpu_of.update({o.path: o.cpu for o in res.values()})

    print("\n## Brackets per seed (V*: geometric mean of the ends)\n")
    print("| Delta | delta_mu | mu_hold | seed | V held | V yielded | V*/Delta | I_last held | I_last yielded | "
          "chi held | detector start at yielded | runs |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    vstar = {}
    for (d, dm, s), res in sorted(results.items()):
        br = bracket(res)
        n = len(res)
        if br is None:
            note = "flows at V = 0" if res[-1].yielded else "holds at the top of the grid"
            print(f"| {d:g} | {dm:g} | {holds[(d, dm)]:.3f} | {s} | {note} | | | | | | | {n} |")
            vstar[(d, dm, s)] = math.nan
            continue
        lo, hi = br
        vlo, vhi = v_grid(d, lo), v_grid(d, hi)
        vs = math.sqrt(vlo * vhi) if lo >= 0 else vhi / math.sqrt(2)
        vstar[(d, dm, s)] = vs
        print(f"| {d:g} | {dm:g} | {holds[(d, dm)]:.3f} | {s} | {vlo:.3g} | {vhi:.3g} | {vs / d:.3g} | "
              f"{res[lo].I_last:.2e} | {res[hi].I_last:.2e} | {res[lo].chi_last:.3f} | {res[hi].detector_start} | {n} |")

    runs_all = [o for res in results.values() for o in res.values()]
    split = [o for o in runs_all if (o.I_hold > I_TH) != o.yielded]
    print(f"\nThe criterion: {len(split)} of {len(runs_all)} runs fall on the other side of I_th if the mean I over "
          f"the whole hold decides instead of its last {WINDOW:g} t_0 (their whole-hold I: "
          f"{', '.join(f'{o.I_hold:.1e}' for o in split)})")

    print("\n## V* per (Delta, delta_mu): geometric mean over seeds, standard error as a factor\n")
    print("| Delta | delta_mu | mu_hold | seeds | V* | V*/Delta | error factor | per seed V*/Delta |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    pts = []
    brk = math.log(math.sqrt(2.0)) / math.sqrt(12.0)  # a uniform place in one bracket
    for d in deltas:
        for dm in dmus:
            logs = [math.log(vstar[(d, dm, s)] / d) for s in seeds]
            m, e, n = gmean_sem(logs)
            if n == 0:
                print(f"| {d:g} | {dm:g} | {holds[(d, dm)]:.3f} | 0 | — | — | — | |")
                continue
            e_tot = math.hypot(e if not math.isnan(e) else 0.0, brk / math.sqrt(n))
            pts.append((d, dm, m, e_tot))
            per = ", ".join("—" if math.isnan(x) else f"{math.exp(x):.3g}" for x in logs)
            print(f"| {d:g} | {dm:g} | {holds[(d, dm)]:.3f} | {n} | {math.exp(m) * d:.3g} | {math.exp(m):.3g} | "
                  f"×÷{math.exp(e_tot):.2f} | {per} |")

    print("\n## Fits ln(V*/Delta) = a ln(delta_mu) + ln C (weighted by the errors above)\n")
    for label, sel in [(f"Delta = {d:g}", [p for p in pts if p[0] == d]) for d in deltas] + [("both Delta", pts)]:
        if len({p[1] for p in sel}) < 2:
            continue
        a_, b_, sa, sb, c2 = fit_line([math.log(p[1]) for p in sel], [p[2] for p in sel], [1 / p[3] ** 2 for p in sel])
        print(f"- {label}: a = {a_:.3f} ± {sa:.3f} (chi2/dof {c2:.2f}; error scaled by sqrt(chi2/dof) if > 1: "
              f"± {sa * math.sqrt(max(c2, 1)):.3f}), C = {math.exp(b_):.3g}")
        for shift in (-1, 1):
            sel2 = [(p[0], p[1] + shift * mu_c_err[p[0]], p[2], p[3]) for p in sel]
            a2, _, _, _, _ = fit_line([math.log(p[1]) for p in sel2], [p[2] for p in sel2],
                                      [1 / p[3] ** 2 for p in sel2])
            print(f"  - with mu_c {'+' if shift > 0 else '-'}1 sigma (delta_mu shifted by {shift:+d}·sigma_mu_c): a = {a2:.3f}")
    print("  theory: a = 1/(1+theta_s) = 1.5 (theta_s = -1/3), 1.28 (theta_s = -0.219)")
    print("\n## mu_c free, the exponent fixed: ln(V*/Delta) = a ln(mu_c - mu_hold) + ln C (chi2 scan, 1 sigma: chi2_min + 1)\n")
    for d in deltas:
        sel = [p for p in pts if p[0] == d]
        if len(sel) < 3:
            continue
        mh = np.array([holds[(d, p[1])] for p in sel])
        y = np.array([p[2] for p in sel])
        w = np.array([1 / p[3] ** 2 for p in sel])
        for a_fix in (1.5, 1.28):
            grid = np.arange(mh.max() + 0.001, 0.8, 0.0005)
            c2s = []
            for mc in grid:
                r0 = y - a_fix * np.log(mc - mh)
                lnC = float(w @ r0 / w.sum())
                c2s.append(float(w @ (r0 - lnC) ** 2))
            c2s = np.array(c2s)
            i = int(c2s.argmin())
            inside = grid[c2s <= c2s[i] + 1]
            print(f"- Delta = {d:g}, a = {a_fix}: mu_c = {grid[i]:.3f} (1 sigma {inside.min():.3f}–{inside.max():.3f}), "
                  f"chi2/dof = {c2s[i] / (len(sel) - 2):.2f}")

    print("\n## Fits with delta_mu_s = mu_s - mu_hold, each seed its own packing's strength (one point per seed)\n")
    for label, dsel in [(f"Delta = {d:g}", [d]) for d in deltas] + [("both Delta", deltas)]:
        xs, ys = [], []
        for (d, dm, s), v in vstar.items():
            if d in dsel and not math.isnan(v) and mu_s[(d, s)] - holds[(d, dm)] > 0:
                xs.append(math.log(mu_s[(d, s)] - holds[(d, dm)]))
                ys.append(math.log(v / d))
        if len(xs) >= 3:
            a_, b_, sa, _, c2 = fit_line(xs, ys, [1.0 / brk ** 2] * len(xs))
            print(f"- {label}: a = {a_:.3f} ± {sa * math.sqrt(max(c2, 1)):.3f} ({len(xs)} points, error from the "
                  f"scatter; chi2/dof with the bracket error alone {c2:.1f}), C = {math.exp(b_):.3g}, delta_mu_s "
                  f"{math.exp(min(xs)):.3f}–{math.exp(max(xs)):.3f}")

    if len(deltas) >= 2:
        d1, d2 = deltas[0], deltas[1]
        print(f"\n## Delta scaling: (V*/Delta) at Delta = {d2:g} over (V*/Delta) at {d1:g}\n")
        lr = []
        for dm in dmus:
            p1 = [p for p in pts if p[0] == d1 and p[1] == dm]
            p2 = [p for p in pts if p[0] == d2 and p[1] == dm]
            if p1 and p2:
                r = p2[0][2] - p1[0][2]
                e = math.hypot(p1[0][3], p2[0][3])
                lr.append((r, e))
                print(f"- delta_mu = {dm:g}: ratio {math.exp(r):.3g} ×÷{math.exp(e):.2f} (ln ratio {r:.2f} ± {e:.2f}, "
                      f"{abs(r) / e:.1f} sigma from 1)")

        if lr:
            wsum = sum(1 / e ** 2 for _, e in lr)
            m = sum(r / e ** 2 for r, e in lr) / wsum
            print(f"- all delta_mu (weighted mean of ln ratio): ratio {math.exp(m):.3g} ×÷{math.exp(wsum ** -0.5):.2f}, "
                  f"{abs(m) * math.sqrt(wsum):.1f} sigma from 1; V* ~ Delta^{1 - m / math.log(d1 / d2):.2f} ± "
                  f"{wsum ** -0.5 / math.log(d1 / d2):.2f}")

    print("\n## chi of the held packing (mean over the last 100 t_0 of the hold, runs that held)\n")
    print("| Delta | V/Delta | runs | chi | chi - chi(V = 0) |\n| --- | --- | --- | --- | --- |")
    for d in deltas:
        by_v = {}
        for (dd, dm, s), res in results.items():
            if dd != d:
                continue
            for k, o in res.items():
                if not o.yielded:
                    by_v.setdefault(k, []).append(o.chi_last)
        c0 = np.mean(by_v.get(-1, [math.nan]))
        for k in sorted(by_v):
            c = np.mean(by_v[k])
            print(f"| {d:g} | {v_grid(d, k) / d:.3g} | {len(by_v[k])} | {c:.3f} | {c - c0:.3f} |")

    print("\n## The two steps of the prediction, measured on the held packings\n")
    calib = {}
    for d in deltas:
        xs, ys = [], []
        for (dd, dm, s), res in results.items():
            if dd != d:
                continue
            for k, o in res.items():
                if k >= 0 and not o.yielded and o.chi_last > 0:
                    xs.append(math.log(v_grid(d, k) / d))
                    ys.append(math.log(o.chi_last))
        if len(set(xs)) >= 2:
            a_, b_, sa, _, c2 = fit_line(xs, ys, [1.0] * len(xs))
            calib[d] = {"e": a_, "A": math.exp(b_)}
            print(f"- Delta = {d:g}: chi of the held packing = {math.exp(b_):.3g} (V/Delta)^e, e = {a_:.3f} "
                  f"± {sa * math.sqrt(c2):.3f} ({len(xs)} held runs with V > 0, V/Delta {math.exp(min(xs)):.3g}"
                  f"–{math.exp(max(xs)):.3g}; theory: e = 1 + theta_s = 0.667 or 0.781)")
        cs, ds = [], []
        for (dd, dm, s), res in results.items():
            br = bracket(res)
            if dd == d and br is not None and br[0] >= 0:
                cs.append(res[br[0]].chi_last)
                ds.append(dm)
        if len(set(ds)) >= 2:
            cs, ds = np.asarray(cs), np.asarray(ds)
            B = float(ds @ cs / (cs @ cs))
            r = ds - B * cs
            sB = math.sqrt(float(r @ r) / (len(ds) - 1) / float(cs @ cs))
            a_, b_, sa, _, c2 = fit_line(np.log(ds), np.log(cs), [1.0] * len(ds))
            if d in calib:
                calib[d]["B"] = B
            print(f"  chi at the held end of the bracket against delta_mu: delta_mu = B chi with B = b mu_c = {B:.3f} "
                  f"± {sB:.3f} (b = {B / mu_c[d]:.2f}); log slope d ln chi / d ln delta_mu = {a_:.2f} ± "
                  f"{sa * math.sqrt(c2):.2f} (theory: 1)")

    if hold_check:
        print(f"\n## Hold time: the held end of each bracket at Delta = {deltas[0]:g}, delta_mu = 0.05, held 3 T\n")
        print("| seed | V | I_last (T) | I_last (3 T) | yielded (3 T) |\n| --- | --- | --- | --- | --- |")
        d = deltas[0]
        with cf.ThreadPoolExecutor(a.jobs) as ex:
            jobs = []
            for s in seeds:
                res = results.get((d, 0.05, s))
                br = bracket(res) if res else None
                if br is None or br[0] < 0:
                    continue
                V = v_grid(d, br[0])
                sets = yield_sets(d, holds[(d, 0.05)], V, s)
                sets = [x if not x.startswith("stress.hold=") else f"stress.hold={3 * HOLD:g}" for x in sets]
                name = f"yield_D{d:g}_hold{holds[(d, 0.05)]:.3f}_V{V:.4g}_seed{s}_T{3 * HOLD:g}"
                jobs.append((s, V, res[br[0]], ex.submit(run, a.gouge, a.out, name, STRESS_SCENE, sets)))
        for s, V, o, f in jobs:
            path, cpu = f.result()
            cpu_of[path] = cpu
            with h5py.File(path) as h:
                ts = h["timeseries"]
                t, I, ph = ts["time"][:], ts["I"][:], ts["stress_phase"][:]
                hold = ph == 1
                last = hold & (t > t[hold][-1] - WINDOW)
                I3 = float(I[last].mean())
                y = int(h["flow_events"].attrs["runaway_cycles"]) > 0 or I3 > I_TH
            print(f"| {s} | {V:.3g} | {o.I_last:.2e} | {I3:.2e} | {int(y)} |")

    print("\n## theory: gouge theory noise --yield (defaults b = 0.3, C_chi = C_ext = 1, chi_c = 0)\n")
    for d in deltas:
        for th in (-1 / 3, -0.219):
            ok = [dm for dm in dmus if dm < 0.3 * mu_c[d]]
            if not ok:
                continue
            cmd = [a.gouge, "theory", "noise", "--yield", "--delta-mu", ",".join(f"{x:g}" for x in ok),
                   "--Delta", f"{d:g}", "--mu-c", f"{mu_c[d]:.4f}", "--theta-s", f"{th:.6g}"]
            r = subprocess.run(cmd, capture_output=True, text=True)
            print("    " + " ".join(cmd[1:]))
            for line in r.stdout.strip().splitlines():
                print("    " + line)
    print("\n## theory at the parameters measured above: theta_s = e - 1, C_chi = 2 A (C_ext = 1), b = B/mu_c\n")
    for d in deltas:
        c = calib.get(d)
        if not c or "B" not in c or not -1 < c["e"] - 1 < 0:
            continue
        b = c["B"] / mu_c[d]
        ok = [dm for dm in dmus if dm < b * mu_c[d]]
        cmd = [a.gouge, "theory", "noise", "--yield", "--delta-mu", ",".join(f"{x:g}" for x in ok),
               "--Delta", f"{d:g}", "--mu-c", f"{mu_c[d]:.4f}", "--theta-s", f"{c['e'] - 1:.4f}",
               "--C-chi", f"{2 * c['A']:.4f}", "--b", f"{b:.4f}"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        print("    " + " ".join(cmd[1:]))
        for line in (r.stdout.strip() or r.stderr.strip()).splitlines():
            print("    " + line)
    print(f"\nCPU time (user + system) of the {len(_made_now)} runs made now: {sum(_made_now.values()) / 60:.1f} min; "
          f"of all {len(cpu_of)} runs used, reused ones as measured when they ran: {sum(cpu_of.values()) / 60:.1f} min")


if __name__ == "__main__":
    main()
