#!/usr/bin/python3
"""Run gouge and LAMMPS on the same scenes and print the comparison table of docs/validation.md.

    /usr/bin/python3 validation/lammps/compare.py --lmp PATH/TO/lmp [--gouge build/cli/gouge]
        [--workdir validation-runs] [--part walls|le|all] [--seeds 1 2] [--n 400]
        [--points 0 1] [--mu-p 0.3 0] [--dt-over-tc 0.02] [--gouge-alt PATH [--alt-label TEXT]]

Every LAMMPS parameter is derived from the gouge run of the same point (its /info
attributes): k_n, k_t, the dashpot (gouge's zeta, passed to LAMMPS as the textbook e that
gives the same zeta), dt, L_x; lengths and times are converted to LAMMPS's d_small units
(gouge's D̄ = 1.2 d_small, its time unit = 1.2 LAMMPS time units; stresses and velocities
are the same numbers). Run from the repository root; the LAMMPS decks are the files
beside this script. Nothing is written outside --workdir.

--gouge-alt adds a second gouge build, run on the same seeds (its files carry the suffix -alt):
docs/validation.md uses it for gouge patched to LAMMPS's time levels (lammps_time_levels.patch
beside this script), with the seed-by-seed difference of the two gouges in the last column.
"""
import argparse
import math
import os
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCALE = 1.2  # gouge's D̄ in d_small (bidisperse 1 : 1.4)
# (I, Δ, transient strain, measured strain) of the two walls points, in gouge units
WALL_POINTS = [(1e-2, 1e-3, 1.0, 3.0), (2e-3, 1e-2, 0.5, 2.0)]
MU_PS = [0.3, 0.0]
# Lees–Edwards at fixed φ: the bench scene's φ and γ̇ (gouge units)
LE_PHI, LE_GDOT, LE_DELTA = 0.82, 0.012, 1e-3
TOL = 1e-9  # |f_T| >= mu_p f_N (1 - TOL) counts as sliding (LAMMPS); χ checked at 1e-6 and 1e-12


def run_lammps(a, deck, variables, prefix):
    """One LAMMPS run of a deck beside this script with -var settings, log at PREFIX.log."""
    cmd = ["nice", "-n", "10", a.lmp, "-in", os.path.join(HERE, deck), "-log", prefix + ".log", "-screen", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    run(cmd, prefix + ".stdout")


def run(cmd, log):
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit(f"compare.py: command failed ({log}): {' '.join(cmd)}")


def lammps_damping(info):
    """Textbook e whose zeta equals gouge's small-small zeta (LAMMPS coeff_restitution)."""
    d_s = 2.0 / (1.0 + 1.4)
    m_ij = 0.5 * math.pi * d_s**2 / 4
    zeta = info["eta_n_small"] / (2 * math.sqrt(m_ij * info["k_n"]))
    return zeta, math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))


def two_seeds(values):
    """Mean of the seeds and its error from their spread (|a - b|/2 for two)."""
    v = np.asarray(values, dtype=float)
    return v.mean(), v.std(ddof=1) / math.sqrt(len(v)) if len(v) > 1 else float("nan")


def read_dump(path):
    """dump local snapshots -> list of (F_n, |f_T|) arrays."""
    snaps, rows, n = [], [], None
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: NUMBER OF ENTRIES"):
            n = int(lines[i + 1])
        if lines[i].startswith("ITEM: ENTRIES"):
            a = np.loadtxt(lines[i + 1:i + 1 + n], ndmin=2) if n else np.zeros((0, 2))
            snaps.append(a)
            i += n
        i += 1
    return snaps


def contact_stats(snaps, mup, n_free=None, snaps_ff=None, tol=TOL):
    """χ, Z and the clipped fraction of dumped pairs (F_n, |f_T|), gouge's schema-2 convention
    (docs/dem.md): a contact carries a force, F_n > 0; a pair that overlaps with F_n clipped to
    0 is no contact (counted in `clipped` only). χ is over contacts."""
    chi, nc, clipped = [], [], []
    for a in snaps:
        F, ft = a[:, 0], a[:, 1]
        c = F > 0
        sl = ft[c] >= mup * F[c] * (1 - tol)
        chi.append(sl.mean() if c.any() else float("nan"))
        nc.append(int(c.sum()))
        clipped.append(np.mean(~c) if len(F) else 0.0)
    out = {"chi": float(np.mean(chi)), "clipped": float(np.mean(clipped)), "n_contacts": float(np.mean(nc))}
    if snaps_ff is not None:
        nff = np.array([int(np.sum(a[:, 0] > 0)) for a in snaps_ff])
        out["Z"] = float(np.mean((np.array(nc) + nff) / n_free))  # (2 n_ff + n_fw)/n_free
        chi_ff = []
        for a in snaps_ff:
            c = a[:, 0] > 0
            if c.any():
                chi_ff.append(np.mean(a[c, 1] >= mup * a[c, 0] * (1 - tol)))
        out["chi_ff"] = float(np.mean(chi_ff))
        out["Z_ff"] = float(np.mean(2 * nff / n_free))
    elif n_free is not None:
        out["Z"] = float(np.mean(2 * np.array(nc) / n_free))
    return out


def drop_schema1(out):
    """A cached run of a schema-1 build counted χ and Z by another contact convention: rerun it."""
    if os.path.exists(out):
        with h5py.File(out) as f:
            schema1 = "chi_all" not in f["timeseries"]
        if schema1:
            os.remove(out)


def gouge_point(a, scene, sets, tag, binary=None):
    """Run (or reuse) one gouge point; returns its open run file's time series, /info and path.
    `binary` (default --gouge) is the gouge that runs it; another binary's files carry its tag."""
    out = os.path.join(a.workdir, f"gouge-{tag}.h5")
    drop_schema1(out)
    if not os.path.exists(out):
        cmd = ["nice", "-n", "10", binary or a.gouge, "shear", scene, "--out", out]
        for s in sets:
            cmd += ["--set", s]
        run(cmd, out + ".log")
    with h5py.File(out) as f:
        ts = {k: f["timeseries"][k][()] for k in f["timeseries"]}
        info = dict(f["info"].attrs)
    return ts, info, out


def clipped_fraction(ts):
    """Overlapping pairs of free disks whose f_N the dashpot clipped to 0, as a fraction of all
    overlapping pairs (contacts + clipped), per sample then averaged: LAMMPS's `clipped`."""
    n_c, n_k = ts["n_contacts"].astype(float), ts["n_clipped"].astype(float)
    return float(np.mean(n_k / (n_c + n_k)))


def gouge_walls(a, I, delta, st, sm, mup, seed, tag, binary=None):
    sets = [f"particles.n={a.n}", f"particles.seed={seed}", f"contact.delta={delta}", f"contact.mu_p={mup}",
            f"drive.inertial_number={I}", f"run.strain_transient={st}",
            f"run.strain_measure={sm}", "run.sample_every=0.01", "measure.pdf_x=false",
            f"run.dt_over_tc={a.dt_over_tc}"]
    ts, info, out = gouge_point(a, "scenes/default.toml", sets, tag, binary)
    with h5py.File(out) as f:
        y, phi = f["profile/y"][()], f["profile/phi"][()]
        I_bulk = float(f["summary/I_bulk"][()])
    H = ts["H"].mean()
    mid = (y > 0.25 * H) & (y < 0.75 * H)
    # schema 2: chi, Z over free-free contacts with f_N > 0; chi_all, Z_all add the free-wall ones
    res = {"mu": ts["sigma_xy_wall"].mean() / ts["sigma_yy_wall"].mean(),
           "phi_mid": float(phi[mid].mean()), "Z": ts["Z_all"].mean(), "chi": ts["chi_all"].mean(),
           "chi_free_free": ts["chi"].mean(), "Z_ff": ts["Z"].mean(), "I_bulk": I_bulk, "H": H,
           "clipped": clipped_fraction(ts)}
    return res, info


def lammps_walls(a, I, st, sm, mup, seed, info, tag):
    prefix = os.path.join(a.workdir, f"lammps-{tag}")
    data = prefix + ".data"
    lx = info["L_x"] * SCALE
    gen = subprocess.run([sys.executable, os.path.join(HERE, "walls_data.py"), "--n", str(a.n), "--lx", repr(lx),
                          "--seed", str(1000 + seed), "--out", data], capture_output=True, text=True, check=True)
    kv = dict(line.split() for line in gen.stdout.split("\n") if line)
    zeta, eL = lammps_damping(info)
    dt = info["dt"] * SCALE
    gdot = I / SCALE
    steps = lambda strain: int(round(strain / (gdot * dt)))
    nchi = max(10, 10 * round(steps(0.02) / 10))
    nloops = int(round(sm / 0.02))
    mw = 1e9 * math.pi * 1.4**2 / 4  # wall disks: 10^9 large-disk masses
    var = {"data": data, "kn": info["k_n"], "kt": info["k_t"], "eL": repr(eL), "mup": mup, "dt": repr(dt),
           "gdot": repr(gdot), "p": 1.0, "Mw": repr(1.0 * float(kv["top_disk_mass"])), "mw": repr(mw),
           "nprep": int(round(150 / dt)), "ntrans": steps(st), "nchi": nchi, "nloops": nloops,
           "nave": nchi, "out": prefix}
    if not os.path.exists(prefix + ".series.txt"):
        run_lammps(a, "walls.lmp", var, prefix)
    s = np.loadtxt(prefix + ".series.txt", comments="#", ndmin=2)
    syy, sxy, H, nmid, amid, sy, sv, syy2, syv = (s[:, k] for k in range(1, 10))
    slope = (nmid.mean() * syv.mean() - sy.mean() * sv.mean()) / (nmid.mean() * syy2.mean() - sy.mean() ** 2)
    res = {"mu": sxy.mean() / syy.mean(), "phi_mid": float(np.mean(amid / (lx * 0.5 * H))),
           "I_bulk": slope * SCALE, "H": H.mean() / SCALE}
    all_g, ff_g = read_dump(prefix + ".force_level.all.txt"), read_dump(prefix + ".force_level.ff.txt")
    all_e, ff_e = read_dump(prefix + ".end_level.all.txt"), read_dump(prefix + ".end_level.ff.txt")
    g = contact_stats(all_g, mup, a.n, ff_g)
    e = contact_stats(all_e, mup, a.n, ff_e)
    res.update({"chi": g["chi"], "chi_ff": g["chi_ff"], "Z": g["Z"], "Z_ff": g["Z_ff"], "clipped": g["clipped"],
                "chi_end_level": e["chi"],
                "chi_tol_1e-6": contact_stats(all_g, mup, tol=1e-6)["chi"],
                "chi_tol_1e-12": contact_stats(all_g, mup, tol=1e-12)["chi"]})
    return res


def gouge_le(a, seed, tag, binary=None):
    sets = [f"particles.n={a.n_le}", f"particles.seed={seed}", f"contact.delta={LE_DELTA}",
            f"run.strain_transient={a.le_strain_transient}", f"run.strain_measure={a.le_strain_measure}",
            "measure.pdf_x=false", f"run.dt_over_tc={a.dt_over_tc}"]
    ts, info, _ = gouge_point(a, "scenes/bench-le.toml", sets, tag, binary)
    p = 0.5 * (ts["sigma_xx"].mean() + ts["sigma_yy"].mean())
    res = {"mu": ts["sigma_xy"].mean() / ts["sigma_yy"].mean(), "p": p, "sigma_yy": ts["sigma_yy"].mean(),
           "Z": ts["Z_all"].mean(), "chi": ts["chi_all"].mean(), "clipped": clipped_fraction(ts)}
    return res, info


def lammps_le(a, seed, info, tag):
    prefix = os.path.join(a.workdir, f"lammps-{tag}")
    zeta, eL = lammps_damping(info)
    dt = info["dt"] * SCALE
    gdot = LE_GDOT / SCALE
    steps = lambda strain: int(round(strain / (gdot * dt)))
    nchi = steps(0.01)
    common = {"N": a.n_le, "phi": LE_PHI, "gdot": repr(gdot), "kn": info["k_n"], "kt": info["k_t"], "mup": 0.3,
              "eL": repr(eL), "limit": 1, "dt": repr(dt), "skin": 0.2}
    if not os.path.exists(prefix + ".series.txt"):
        prep = dict(common, seed=4000 + seed, neq=steps(a.le_strain_transient), restartout=prefix + ".restart")
        run_lammps(a, "le_prepare.lmp", prep, prefix + ".prep")
        meas = dict(common, rfile=prefix + ".restart", nloops=int(round(a.le_strain_measure / 0.01)), nchi=nchi,
                    out=prefix)
        run_lammps(a, "le_run.lmp", meas, prefix)
    s = np.loadtxt(prefix + ".series.txt", comments="#", ndmin=2)
    sxx, syy, sxy = s[:, 1], s[:, 2], s[:, 3]
    g = contact_stats(read_dump(prefix + ".force_level.all.txt"), 0.3, a.n_le)
    e = contact_stats(read_dump(prefix + ".end_level.all.txt"), 0.3, a.n_le)
    return {"mu": sxy.mean() / syy.mean(), "p": 0.5 * (sxx.mean() + syy.mean()), "sigma_yy": syy.mean(),
            "Z": g["Z"], "chi": g["chi"], "chi_end_level": e["chi"], "clipped": g["clipped"]}


def row(name, cols, ref=None, paired=None):
    """One markdown row: each column's seed mean ± error, then each column against `ref` (the
    LAMMPS values) in σ (errors in quadrature), then, with `paired` = (a, b), the seed-by-seed
    difference a − b (same seed: same packing and walls) ± the standard error of its spread."""
    stats = [two_seeds(c) for c in cols]
    cells = [f"{m:.4f} ± {e:.4f}" for m, e in stats]
    if ref is not None:
        rm, re = two_seeds(ref)
        cells.append(f"{rm:.4f} ± {re:.4f}")
        for m, e in stats:
            s = math.hypot(e, re)
            cells.append(f"{(m - rm) / s:+.1f}" if s > 0 else "nan")
    if paired is not None:
        d = np.asarray(paired[0], dtype=float) - np.asarray(paired[1], dtype=float)
        dm, de = two_seeds(d)
        cells.append(f"{dm:+.4f} ± {de:.4f} ({dm / de:+.1f}σ)" if de > 0 else f"{dm:+.4f}")
    return f"| {name} | " + " | ".join(cells) + " |"


def header(a, have_lmp):
    """The table head: gouge [, the --gouge-alt build] [, LAMMPS and the σ columns] [, paired]."""
    names = ["gouge"] + ([a.alt_label] if a.gouge_alt else [])
    if have_lmp:
        names += ["LAMMPS"] + [f"({n} − LAMMPS)/σ" for n in names]
    if a.gouge_alt:
        names.append(f"gouge − {a.alt_label}, same seeds")
    return "| quantity | " + " | ".join(names) + " |\n|" + " --- |" * (len(names) + 1)


def table(a, rows, G, A, L):
    """rows: (label, gouge key, LAMMPS key); prints one row per quantity."""
    for name, kg, kl in rows:
        cols = [[g[kg] for g in G]] + ([[x[kg] for x in A]] if A else [])
        ref = [l[kl] for l in L] if L else None
        print(row(name, cols, ref, (cols[0], cols[1]) if A else None))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lmp", required=True, help="the LAMMPS binary (GRANULAR package); none: run only gouge")
    ap.add_argument("--gouge", default="build/cli/gouge")
    ap.add_argument("--gouge-alt", dest="gouge_alt", default=None,
                    help="a second gouge build (e.g. one patched with lammps_time_levels.patch): its runs are "
                         "an extra column and the seed-by-seed difference to --gouge")
    ap.add_argument("--alt-label", dest="alt_label", default="gouge, LAMMPS time levels")
    ap.add_argument("--workdir", default="validation-runs")
    ap.add_argument("--part", choices=["walls", "le", "all"], default="all")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--n", type=int, default=400)
    ap.add_argument("--points", type=int, nargs="+", default=[0, 1], help="walls points to run (indices)")
    ap.add_argument("--mu-p", dest="mu_ps", type=float, nargs="+", default=MU_PS, help="walls: the μ_p values")
    ap.add_argument("--n-le", type=int, default=500)
    ap.add_argument("--le-strain-transient", type=float, default=0.5)
    ap.add_argument("--le-strain-measure", type=float, default=2.0)
    ap.add_argument("--dt-over-tc", type=float, default=0.02,
                    help="time step of both codes: the same physical dt, as a fraction of gouge's t_c")
    a = ap.parse_args()
    os.makedirs(a.workdir, exist_ok=True)
    have_lmp = a.lmp != "none"
    if a.part in ("walls", "all"):
        for I, delta, st, sm in [WALL_POINTS[k] for k in a.points]:
            for mup in a.mu_ps:
                G, A, L = [], [], []
                for seed in a.seeds:
                    tag = f"walls-I{I:g}-d{delta:g}-mu{mup:g}-st{st:g}-sm{sm:g}-s{seed}"
                    if a.dt_over_tc != 0.02:
                        tag += f"-dt{a.dt_over_tc:g}"
                    g, info = gouge_walls(a, I, delta, st, sm, mup, seed, tag)
                    G.append(g)
                    if a.gouge_alt:
                        A.append(gouge_walls(a, I, delta, st, sm, mup, seed, tag + "-alt", a.gouge_alt)[0])
                    if have_lmp:
                        L.append(lammps_walls(a, I, st, sm, mup, seed, info, tag))
                if not have_lmp and not a.gouge_alt:
                    continue
                print(f"\nwalls, N = {a.n}, I = {I:g}, Δ = {delta:g}, μ_p = {mup:g}, dt = t_c·{a.dt_over_tc:g}, strain {st:g} + {sm:g} "
                      f"(gouge units; seeds {a.seeds}; error = spread of the seeds)")
                print(header(a, have_lmp))
                rows = [("μ (wall forces, ratio of means)", "mu", "mu"), ("φ, middle half of the gap", "phi_mid", "phi_mid"),
                        ("Z (all contacts)", "Z", "Z"), ("Z (free–free contacts)", "Z_ff", "Z_ff")]
                if mup > 0:
                    rows += [("χ (all contacts)", "chi", "chi"), ("χ (free–free contacts)", "chi_free_free", "chi_ff")]
                rows += [("overlaps with f_N clipped to 0", "clipped", "clipped"), ("I_bulk", "I_bulk", "I_bulk"),
                         ("H [D̄]", "H", "H")]
                table(a, rows, G, A, L)
                if mup > 0 and have_lmp:
                    print(f"LAMMPS χ re-evaluated at end-of-step velocities: "
                          f"{np.mean([l['chi_end_level'] for l in L]):.4f}; χ at tolerance 1e-6 / 1e-9 / 1e-12: "
                          f"{np.mean([l['chi_tol_1e-6'] for l in L]):.5f} / {np.mean([l['chi'] for l in L]):.5f} / "
                          f"{np.mean([l['chi_tol_1e-12'] for l in L]):.5f}")
    if a.part in ("le", "all"):
        G, A, L = [], [], []
        for seed in a.seeds:
            tag = f"le-phi{LE_PHI:g}-s{seed}"
            if a.dt_over_tc != 0.02:
                tag += f"-dt{a.dt_over_tc:g}"
            g, info = gouge_le(a, seed, tag)
            G.append(g)
            if a.gouge_alt:
                A.append(gouge_le(a, seed, tag + "-alt", a.gouge_alt)[0])
            if have_lmp:
                L.append(lammps_le(a, seed, info, tag))
        if not have_lmp and not a.gouge_alt:
            return
        print(f"\nLees–Edwards, N = {a.n_le}, φ = {LE_PHI}, γ̇ = {LE_GDOT} (gouge units), k_n = {1 / LE_DELTA:g}, "
              f"μ_p = 0.3, dt = t_c·{a.dt_over_tc:g} (seeds {a.seeds})")
        print(header(a, have_lmp))
        table(a, [("μ = ⟨σ_xy⟩/⟨σ_yy⟩", "mu", "mu"), ("p", "p", "p"), ("σ_yy", "sigma_yy", "sigma_yy"), ("Z", "Z", "Z"),
                  ("χ", "chi", "chi"), ("overlaps with f_N clipped to 0", "clipped", "clipped")], G, A, L)
        if have_lmp:
            print(f"LAMMPS χ re-evaluated at end-of-step velocities: {np.mean([l['chi_end_level'] for l in L]):.4f}")


if __name__ == "__main__":
    main()
