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
4. Tables: the brackets per seed; V* (geometric mean of the bracket ends) per (delta_mu, Delta)
   as a geometric mean over seeds with its standard error; the fitted exponent a of
   V*/Delta = C delta_mu^a; V*(1e-4)/V*(1e-3) at each delta_mu; chi of the held packing under
   noise against V/Delta; and `gouge theory noise --yield` beside it.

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
    return path, cpu


def mu_c_run(gouge, out, delta, seed):
    sets = ["particles.n=128", f"particles.seed={seed}", f"contact.delta={delta:g}", "contact.mu_p=0.3",
            "drive.inertial_number=1e-3", "run.strain_transient=0.5", "run.strain_measure=2",
            "run.sample_every=0.01"]
    return run(gouge, out, f"muc_D{delta:g}_seed{seed}", FLOW_SCENE, sets)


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
            self.runaway = int(f["flow_events"].attrs["runaway_cycles"])
            self.detector_start = int(f["flow_events"].attrs["started"])
        self.yielded = self.runaway > 0 or self.hold_time < HOLD - 2 or self.I_last > I_TH


def chain(gouge, out, delta, dmu, mu_hold, seed):
    """V = 0, the top of the grid, then bisection: returns {k: Outcome}, k = -1 for V = 0."""
    res = {}

    def ev(k):
        if k not in res:
            V = v_grid(delta, k)
            name = f"yield_D{delta:g}_hold{mu_hold:.3f}_V{V:.4g}_seed{seed}"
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
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gouge", default="build/cli/gouge")
    ap.add_argument("--out", default="runs/yield")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--deltas", default=",".join(f"{d:g}" for d in DELTAS))
    ap.add_argument("--delta-mus", default=",".join(f"{d:g}" for d in DELTA_MUS))
    ap.add_argument("--seeds", default=",".join(str(s) for s in SEEDS))
    a = ap.parse_args()
    deltas = [float(x) for x in a.deltas.split(",")]
    dmus = [float(x) for x in a.delta_mus.split(",")]
    seeds = [int(x) for x in a.seeds.split(",")]
    os.makedirs(a.out, exist_ok=True)
    cpu_total = 0.0

    # 1. mu_c per Delta
    mu_c, mu_c_err, mu_c_seeds = {}, {}, {}
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        futs = {(d, s): ex.submit(mu_c_run, a.gouge, a.out, d, s) for d in deltas for s in MU_C_SEEDS}
    for d in deltas:
        vals = []
        for s in MU_C_SEEDS:
            path, cpu = futs[(d, s)].result()
            cpu_total += cpu
            with h5py.File(path) as f:
                vals.append(float(f["summary"]["mu_wall"][()]))
        m = sum(vals) / len(vals)
        e = math.sqrt(sum((v - m) ** 2 for v in vals) / (len(vals) - 1)) / math.sqrt(len(vals))
        mu_c[d], mu_c_err[d], mu_c_seeds[d] = m, e, vals

    print("## mu_c (rate-controlled walls, N = 128, I = 1e-3, strain 0.5 + 2)\n")
    print("| Delta | mu_c | per seed |\n| --- | --- | --- |")
    for d in deltas:
        print(f"| {d:g} | {mu_c[d]:.4f} ± {mu_c_err[d]:.4f} | {', '.join(f'{v:.4f}' for v in mu_c_seeds[d])} |")

    # 2-3. the chains
    holds = {(d, dm): round(mu_c[d] - dm, 3) for d in deltas for dm in dmus}
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        futs = {(d, dm, s): ex.submit(chain, a.gouge, a.out, d, dm, holds[(d, dm)], s)
                for d in deltas for dm in dmus for s in seeds}
        results = {k: f.result() for k, f in futs.items()}
    for res in results.values():
        cpu_total += sum(o.cpu for o in res.values())

    print("\n## Brackets per seed (V*: geometric mean of the ends)\n")
    print("| Delta | delta_mu | mu_hold | seed | V held | V yielded | V*/Delta | I_last held | I_last yielded | "
          "detector start at yielded | runs |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    vstar = {}
    for (d, dm, s), res in sorted(results.items()):
        br = bracket(res)
        n = len(res)
        if br is None:
            note = "flows at V = 0" if res[-1].yielded else "holds at the top of the grid"
            print(f"| {d:g} | {dm:g} | {holds[(d, dm)]:.3f} | {s} | {note} | | | | | | {n} |")
            vstar[(d, dm, s)] = math.nan
            continue
        lo, hi = br
        vlo, vhi = v_grid(d, lo), v_grid(d, hi)
        vs = math.sqrt(vlo * vhi) if lo >= 0 else vhi / math.sqrt(2)
        vstar[(d, dm, s)] = vs
        print(f"| {d:g} | {dm:g} | {holds[(d, dm)]:.3f} | {s} | {vlo:.3g} | {vhi:.3g} | {vs / d:.3g} | "
              f"{res[lo].I_last:.2e} | {res[hi].I_last:.2e} | {res[hi].detector_start} | {n} |")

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

    if len(deltas) >= 2:
        d1, d2 = deltas[0], deltas[1]
        print(f"\n## Delta scaling: (V*/Delta) at Delta = {d2:g} over (V*/Delta) at {d1:g}\n")
        for dm in dmus:
            p1 = [p for p in pts if p[0] == d1 and p[1] == dm]
            p2 = [p for p in pts if p[0] == d2 and p[1] == dm]
            if p1 and p2:
                r = p2[0][2] - p1[0][2]
                e = math.hypot(p1[0][3], p2[0][3])
                print(f"- delta_mu = {dm:g}: ratio {math.exp(r):.3g} ×÷{math.exp(e):.2f} (ln ratio {r:.2f} ± {e:.2f}, "
                      f"{abs(r) / e:.1f} sigma from 1)")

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
    print(f"\nCPU time of all runs (user + system, as measured when each ran): {cpu_total / 60:.1f} min")


if __name__ == "__main__":
    main()
