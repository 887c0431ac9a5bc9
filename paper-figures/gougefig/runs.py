"""Reading gouge run files (docs/schema.md, schema_version 1 and 2) and combining seeds.

A point of a figure is one parameter set (N, Delta, I, mu_p, ...) run with one or more
seeds. Its mean is the mean over seeds; its error is the larger of the within-run error
(the run's own `error` attribute, halves or blocks, combined as sqrt(sum e^2)/n) and the
standard error of the seed means (std/sqrt(n)), so a verdict never relies on one seed's
optimistic error bar.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

SCHEMA_VERSIONS = (1, 2)


@dataclass
class Estimate:
    mean: float
    error: float
    half1: float = math.nan
    half2: float = math.nan
    error_blocks: float = math.nan
    blocks: int = 0


@dataclass
class Run:
    path: str
    attrs: dict            # resolved scene keys, flat ('contact.delta' -> 1e-3), and root attributes
    info: dict             # /info attributes
    summary: dict = field(default_factory=dict)   # name -> Estimate

    # Parameters of the point, from the resolved scene (never from the file name).
    @property
    def N(self) -> int:
        return int(self.attrs["particles.n"])

    @property
    def seed(self) -> int:
        return int(self.attrs["particles.seed"])

    @property
    def mu_p(self) -> float:
        return float(self.attrs["contact.mu_p"])

    @property
    def delta_set(self) -> float:
        return float(self.attrs["contact.delta"])

    @property
    def I_set(self) -> float:
        return float(self.attrs["drive.inertial_number"])

    @property
    def Delta(self) -> float:
        """Delta at the pressure the flow has (/summary/Delta, schema 2), else the scene's."""
        e = self.summary.get("Delta")
        return e.mean if e is not None else self.delta_set

    @property
    def strain_measure(self) -> float:
        return float(self.attrs["run.strain_measure"])

    def value(self, name: str) -> Estimate:
        if name not in self.summary:
            raise KeyError(f"{self.path}: no /summary/{name} (is its [measure] switch on?)")
        return self.summary[name]

    def key(self, *names: str) -> tuple:
        """The run's values of the named scene keys (for grouping)."""
        return tuple(self.attrs[n] for n in names)


def _attr(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray) and v.size == 1:
        return v.item()
    return v


def read_run(path: str, series: bool = False):
    """One run file. With series=True also returns (timeseries dict, pdf dict, profile dict)."""
    import h5py
    with h5py.File(path, "r") as f:
        attrs = {k: _attr(v) for k, v in f.attrs.items()}
        if attrs.get("schema") != "gouge-run":
            raise ValueError(f"{path}: not a gouge run file (schema = {attrs.get('schema')!r})")
        if int(attrs.get("schema_version", 0)) not in SCHEMA_VERSIONS:
            raise ValueError(f"{path}: schema_version {attrs.get('schema_version')} not in {SCHEMA_VERSIONS}")
        info = {k: _attr(v) for k, v in f["info"].attrs.items()} if "info" in f else {}
        run = Run(path=path, attrs=attrs, info=info)
        for name, ds in f["summary"].items():
            if not hasattr(ds, "shape") or ds.shape not in ((), (1,)):
                continue
            a = ds.attrs
            run.summary[name] = Estimate(
                mean=float(ds[()]), error=float(a.get("error", math.nan)),
                half1=float(a.get("half1", math.nan)), half2=float(a.get("half2", math.nan)),
                error_blocks=float(a.get("error_blocks", math.nan)), blocks=int(a.get("blocks", 0)))
        if not series:
            return run
        ts = {k: np.asarray(v) for k, v in f["timeseries"].items()} if "timeseries" in f else {}
        pdf = {k: np.asarray(v) for k, v in f["pdf"].items()} if "pdf" in f else {}
        if "pdf" in f:
            pdf.update({k: _attr(v) for k, v in f["pdf"].attrs.items()})
        prof = {k: np.asarray(v) for k, v in f["profile"].items()} if "profile" in f else {}
        return run, ts, pdf, prof


def load_runs(paths_or_dir) -> list[Run]:
    """Every run file of a folder (or a list of paths), sorted by path."""
    if isinstance(paths_or_dir, (str, os.PathLike)) and os.path.isdir(paths_or_dir):
        d = os.fspath(paths_or_dir)
        paths = sorted(os.path.join(d, p) for p in os.listdir(d) if p.endswith(".h5"))
    else:
        paths = sorted(map(os.fspath, paths_or_dir))
    return [read_run(p) for p in paths]


def group_by(runs, *names: str) -> dict:
    """{tuple of scene-key values: [runs]} in sorted key order."""
    out: dict = {}
    for r in runs:
        out.setdefault(r.key(*names), []).append(r)
    return dict(sorted(out.items()))


@dataclass
class Point:
    """One parameter point over its seeds."""
    runs: list
    mean: float
    error: float          # max(within-run, seed spread), see module docstring
    error_within: float
    error_seeds: float    # NaN with one seed
    half1: float
    half2: float

    @property
    def n_seeds(self) -> int:
        return len(self.runs)


def combine_seeds(runs, name: str) -> Point:
    """The mean of /summary/<name> over the runs (seeds) of one point, with its error."""
    est = [r.value(name) for r in runs]
    m = np.array([e.mean for e in est])
    good = np.isfinite(m)
    if not good.any():
        return Point(runs, math.nan, math.nan, math.nan, math.nan, math.nan, math.nan)
    m = m[good]
    e = np.array([x.error for x in est])[good]
    n = len(m)
    within = float(np.sqrt(np.nansum(e ** 2)) / n)
    seeds = float(np.std(m, ddof=1) / math.sqrt(n)) if n >= 2 else math.nan
    err = max(within, seeds) if n >= 2 else within
    h1 = float(np.nanmean([x.half1 for x, g in zip(est, good) if g]))
    h2 = float(np.nanmean([x.half2 for x, g in zip(est, good) if g]))
    return Point(runs, float(np.mean(m)), err, within, seeds, h1, h2)


def curve(runs, y: str, x: str = "I", by=("particles.n", "contact.delta", "contact.mu_p",
                                         "drive.inertial_number")) -> dict:
    """Points of y against x (a /summary name, e.g. I, or 's' = I/Delta^(1/4)), one per
    parameter set `by` (seeds combined). Returns {'x','x_err','y','y_err','n_seeds',...}."""
    rows = []
    for key, rs in group_by(runs, *by).items():
        py = combine_seeds(rs, y)
        if x == "s":
            pI = combine_seeds(rs, "I")
            delta = float(np.mean([r.Delta for r in rs]))
            xv, xe = pI.mean / delta ** 0.25, pI.error / delta ** 0.25
        else:
            px = combine_seeds(rs, x)
            xv, xe = px.mean, px.error
        rows.append(dict(key=list(key), x=xv, x_err=xe, y=py.mean, y_err=py.error, n_seeds=py.n_seeds,
                         y_err_within=py.error_within, y_err_seeds=py.error_seeds,
                         y_half1=py.half1, y_half2=py.half2,
                         strain_measure=float(np.mean([r.strain_measure for r in rs])),
                         y_error_blocks=float(np.sqrt(np.nanmean([r.value(y).error_blocks ** 2 for r in rs]))),
                         core_seconds=float(sum(r.info.get("wall_time_seconds", math.nan) for r in rs))))
    rows.sort(key=lambda r: r["x"])
    return rows
