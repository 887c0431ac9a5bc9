"""Calling `gouge theory` (the C++ solver; Python never re-implements the theory)."""
from __future__ import annotations

import csv
import io
import json
import os
import subprocess

import numpy as np


def run(gouge: str, sub: str, **flags) -> dict:
    """`gouge theory SUB --flag value ...` -> {column: np.array} from its CSV output.
    Flags: python names with '_' for '-', values as strings, lists or True (a bare flag)."""
    cmd = [gouge, "theory", sub]
    for k, v in flags.items():
        if v is None or v is False:
            continue
        name = "--" + k.replace("_", "-")
        if k in ("I", "Delta", "Q", "V", "C"):
            name = "--" + k
        if k == "params":
            name = "--params"
        if v is True:
            cmd.append(name)
        elif isinstance(v, (list, tuple)):
            cmd += [name, ",".join(repr(float(x)) for x in v)]
        else:
            cmd += [name, str(v)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: {r.stderr.strip()}")
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    if not rows:
        raise RuntimeError(f"{' '.join(cmd)}: no output")
    return {k: np.array([float(row[k]) for row in rows]) for k in rows[0]}, " ".join(
        os.path.basename(c) if i == 0 else c for i, c in enumerate(cmd))


def report_prefactors(report_json: str, theta_s: float = -1.0 / 3.0) -> dict:
    """Calibrated prefactors of the closure (C_R, C_L, C_chi, CQ_A2) from `gouge report`,
    at theta_s = -1/3, for the family with the most points."""
    with open(report_json) as f:
        rep = json.load(f)
    best = {}
    for p in rep.get("prefactors", []):
        if abs(p.get("theta_s", 0) - theta_s) > 1e-9 or p.get("value") is None:
            continue
        if p["name"] not in best or p.get("n_points", 0) > best[p["name"]].get("n_points", 0):
            best[p["name"]] = p
    return {k: v["value"] for k, v in best.items()}


def params_file(report_dir: str) -> str | None:
    """The parameter file `gouge report` writes for `gouge theory --params`, if this
    version of gouge has one (documented in docs/fits.md when it lands)."""
    for name in sorted(os.listdir(report_dir)) if os.path.isdir(report_dir) else []:
        if "param" in name and name.endswith((".toml", ".json", ".csv")):
            return os.path.join(report_dir, name)
    return None


def supports_params(gouge: str) -> bool:
    r = subprocess.run([gouge, "theory", "mu", "--help"], capture_output=True, text=True)
    return "--params" in r.stdout
