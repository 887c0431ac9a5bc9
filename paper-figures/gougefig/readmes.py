"""Write paper-figures/FIG/README.md for every figure: what it shows, the paper's claim,
the command, the estimated and measured cost per preset, and the verdict of the last run.

    python3 -m gougefig.readmes --out OUT --gouge GOUGE [--figures FIG ...]

Estimated cost: the dry-run model (rates.yaml and each point's steps). Measured cost: the sum
of the CPU time Snakemake's benchmark file recorded for each of the figure's points found in
OUT/runs (runs/HASH.benchmark.tsv, `cpu_time`), or, for a point without one, its
/info/wall_time_seconds (one thread; on a loaded machine several times its CPU time).
"""
from __future__ import annotations

import argparse
import csv
import json
import os

from . import catalogue, runs as rn, sweep as sw

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(HERE)


def point_cpu_seconds(h5):
    """CPU seconds of one point: its benchmark file's cpu_time, else the run's wall time."""
    b = h5[:-3] + ".benchmark.tsv"
    if os.path.exists(b):
        with open(b) as f:
            row = next(csv.DictReader(f, delimiter="\t"), None)
        if row and row.get("cpu_time") not in (None, "", "NA"):
            return float(row["cpu_time"])
    return rn.read_run(h5).info.get("wall_time_seconds", 0.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True, nargs="+", help="output folders of make (searched in order)")
    ap.add_argument("--gouge", required=True)
    ap.add_argument("--presets", nargs="+", default=["tiny", "quick", "paper"])
    ap.add_argument("--figures", nargs="+", default=None,
                    help="write only these figures' READMEs (default: every figure)")
    a = ap.parse_args()
    rates = sw.load_rates(os.path.join(HERE, "rates.yaml"))
    cache = sw.Cache(os.path.join(a.out[0], "runs", ".resolved-scenes.json"))
    cost = {}    # fig -> preset -> dict
    for pname in a.presets:
        preset = sw.load_preset(os.path.join(HERE, "presets", pname + ".yaml"))
        pts = sw.sweep_points(preset, REPO, a.gouge, cache)
        for fig, spec in catalogue.figures_of(preset).items():
            if a.figures and fig not in a.figures:
                continue
            names = {p.name: p for s in spec.get("sweeps", []) for p in pts[s]}
            est = sum(sw.estimate(p, rates)["seconds"] for p in names.values()) / 3600
            measured, found = 0.0, 0
            for n in names:
                for o in a.out:
                    f = os.path.join(o, "runs", n + ".h5")
                    if os.path.exists(f):
                        measured += point_cpu_seconds(f)
                        found += 1
                        break
            verdict = None
            for o in a.out:
                j = os.path.join(o, pname, fig, fig + ".json")
                if os.path.exists(j):
                    with open(j) as fh:
                        verdict = json.load(fh)["verdict"]
                    break
            cost.setdefault(fig, {})[pname] = dict(points=len(names), est_h=est, measured_s=measured,
                                                   found=found, verdict=verdict)
    for fig, meta in catalogue.FIGURES.items():
        if a.figures and fig not in a.figures:
            continue
        lines = [f"# {fig}: {meta['title']}", "", catalogue.SHOWS[fig], "",
                 f"**The paper's claim.** {meta['claim']}", "",
                 "```sh", f"paper-figures/make {fig} --preset quick --cores 2", "```", "",
                 f"Output: `out/figures/PRESET/{fig}/{fig}.png`, `.pdf` and `.json` (the numbers plotted, the "
                 "theory lines and their source, and the verdict).", ""]
        if fig in catalogue.THEORY:
            lines += ["**Theory line.** From `gouge theory` with the paper's parameters; with `calibrate: SWEEP` "
                      "in the preset (quick and paper calibrate from their `chi` sweep) the closure's prefactors "
                      "(C_R, C_L, C_chi, chi_c, theta_s, Q) come from the parameter file that sweep's `gouge report` "
                      "wrote (`theory_params_<family>.toml`, the family with the most runs), passed as "
                      "`gouge theory --params FILE`; how they are calibrated: docs/fits.md, \"The closure's "
                      "prefactors and the parameter file\". The JSON's `theory_source` names the file and the values.", ""]
        elif fig in ("fig2b", "fig5b", "fig6a"):
            lines += ["**Theory lines.** The closure (`gouge theory closure`; fig2b also Eq. 8 at chi_c = 0 and Eq. A.2 "
                      "from `gouge theory finite-size`) with `--params` the parameter file written by the same sweep's "
                      "`gouge report`: C_R from R against Q L_T^2 s^2 (Eq. 4), C_L from L_T against 1/chi (Eq. 5), "
                      "C_chi and chi_c from chi against R^((1+theta_s)/2) (Eq. 8), theta_s from P(x), Q from the runs, "
                      "each with a 95% interval (fit joined with a bootstrap over runs; docs/fits.md). Without a file "
                      "no closure line is drawn and `theory_source` says so.", ""]
        elif fig == "noise":
            lines += ["**Measurements.** mu at the smallest I against V = 0 in standard errors; Delta_mu_hyst per "
                      "curve (resolved at 3 sigma or not, and what would resolve it); the crossover I_dagger where "
                      "R(I, V) = 2 R(I, 0) (R(I, 0) interpolated in log-log at the forced point's measured I; errors by "
                      "Monte Carlo over the points' errors), and log I_dagger = c0 + a log V + b log Delta fitted on every "
                      "Monte Carlo draw, against Eq. 13's a = 2 + theta_s, b = -7/4 - theta_s (a + b = 1/4 at fixed "
                      "V/Delta) and a = 2/gamma from the unforced R(I) ~ (I/Delta^(1/4))^gamma; with a second restitution, "
                      "the ratio of I_dagger against Q^(-1/2). docs/hysteresis.md, \"mu(I) under external noise\".", "",
                      "**Theory lines.** `gouge theory noise` (Eq. 13 with the closure) at each measured V and Delta, "
                      "with `--params` the parameter file of the `noise_ref` sweep's `gouge report` (the unforced points) "
                      "and `--C-ext` the measured (R(I,V) - R(I,0))/(V/Delta)^2 where the forcing dominates; the same "
                      "I_dagger definition is applied to the theory's R_tot, and Eq. 13's own I_dagger (chi_c = 0) is "
                      "given beside it.", ""]
        lines += ["## Cost", "", "| preset | points | estimated core-hours | measured CPU core-hours (points found) |",
                  "| --- | --- | --- | --- |"]
        for pname, c in cost.get(fig, {}).items():
            m = f"{c['measured_s'] / 3600:.3g} ({c['found']} of {c['points']})" if c["found"] else "not run"
            lines.append(f"| {pname} | {c['points']} | {c['est_h']:.3g} | {m} |")
        lines += ["", "Estimated: the `--dry-run` model (paper-figures/README.md: each point's steps over the "
                  "particle-steps per CPU-second of rates.yaml); measured: the sum of the points' CPU time from "
                  "Snakemake's benchmark files (docs/figures.md has how, and the whole preset's CPU and wall time). "
                  "Points shared with other figures are counted in each.", "", "## Verdicts", ""]
        for pname, c in cost.get(fig, {}).items():
            if c["verdict"]:
                lines.append(f"- **{pname}**: {c['verdict']}")
        if not any(c["verdict"] for c in cost.get(fig, {}).values()):
            lines.append("- not run yet")
        d = os.path.join(HERE, fig)
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "README.md"), "w") as f:
            f.write("\n".join(lines) + "\n")
    cache.save()
    print(f"wrote {len(a.figures) if a.figures else len(catalogue.FIGURES)} READMEs")


if __name__ == "__main__":
    main()
