"""Sweeps: a preset file (YAML) -> parameter points -> resolved scenes -> point names.

A preset names a base scene, keys set for every point, and sweeps. A sweep is a list of
grids; a grid is the product of its key lists, times its optional `zip` list (entries whose
keys change together, e.g. an inertial number with the strain it needs). A point's name is
a short hash of its resolved scene (`gouge shear --print-scene`, defaults filled in, without
`run.threads`, which never changes the output, nor `[snapshot]` when it asks for none), so a point shared by two sweeps or presets
runs once and a finished point is never run again.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import subprocess
from dataclasses import dataclass

import yaml

HASH_LENGTH = 12


@dataclass
class Point:
    name: str          # hash of the resolved scene
    scene: str         # base scene file
    sets: dict         # key -> value (strings as written to --set)
    resolved: str      # the resolved scene TOML


def _fmt(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return v
    return repr(v) if isinstance(v, float) else str(v)


def load_preset(path: str) -> dict:
    with open(path) as f:
        p = yaml.safe_load(f)
    for key in ("scene", "sweeps", "figures"):
        if key not in p:
            raise ValueError(f"{path}: preset key '{key}' is required")
    p.setdefault("set", {})
    p["name"] = os.path.splitext(os.path.basename(path))[0]
    return p


def expand_grid(grid: dict) -> list[dict]:
    grid = dict(grid)
    zipped = grid.pop("zip", [{}])
    keys = list(grid)
    lists = [v if isinstance(v, list) else [v] for v in grid.values()]
    out = []
    for combo in itertools.product(*lists):
        for z in zipped:
            d = dict(zip(keys, combo))
            d.update(z)
            out.append(d)
    return out


def resolve(gouge: str, scene: str, sets: dict) -> str:
    cmd = [gouge, "shear", scene, "--print-scene"]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={_fmt(v)}"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise ValueError(f"scene {scene} with {sets}: {r.stderr.strip()}")
    return r.stdout


def point_name(resolved: str) -> str:
    """Hash of the resolved scene without the keys that never change a run's results:
    run.threads (bit-identical output), and the [snapshot] table when it asks for no snapshot
    (so points computed before snapshots existed keep their names)."""
    lines, section, snap = [], "", []
    for ln in resolved.splitlines():
        t = ln.strip()
        if t.startswith("["):
            section = t
        if section == "[snapshot]":
            snap.append(ln)
            continue
        if section == "[run]" and t.startswith("threads"):
            continue
        lines.append(ln)
    if any(s.replace(" ", "") not in ("[snapshot]", "count=0", "") for s in snap):
        lines += snap
    while lines and not lines[-1].strip():
        lines.pop()
    return hashlib.sha256("\n".join(lines).encode()).hexdigest()[:HASH_LENGTH]


class Cache:
    """Resolved scenes keyed by (scene text, sets), kept in a JSON file beside the runs so
    that parsing a large preset does not call gouge once per point every time."""

    def __init__(self, path: str | None):
        self.path = path
        self.data = {}
        if path and os.path.exists(path):
            with open(path) as f:
                self.data = json.load(f)
        self.dirty = False

    @staticmethod
    def _key(scene, sets):
        with open(scene) as f:
            text = f.read()
        return hashlib.sha256((text + json.dumps(sets, sort_keys=True, default=str)).encode()).hexdigest()

    def get(self, gouge, scene, sets):
        k = self._key(scene, sets)
        if k not in self.data:
            self.data[k] = resolve(gouge, scene, sets)
            self.dirty = True
        return self.data[k]

    def prefetch(self, gouge, scene, list_of_sets, workers=8):
        """Resolve the scenes not cached yet, several gouge processes at a time."""
        from concurrent.futures import ThreadPoolExecutor
        todo = {}
        for sets in list_of_sets:
            k = self._key(scene, sets)
            if k not in self.data:
                todo[k] = sets
        if not todo:
            return
        with ThreadPoolExecutor(workers) as ex:
            for k, res in zip(todo, ex.map(lambda st: resolve(gouge, scene, st), todo.values())):
                self.data[k] = res
        self.dirty = True

    def save(self):
        if self.path and self.dirty:
            os.makedirs(os.path.dirname(self.path) or ".", exist_ok=True)
            tmp = f"{self.path}.tmp-{os.getpid()}"
            with open(tmp, "w") as f:
                json.dump(self.data, f)
            os.replace(tmp, self.path)


def sweep_points(preset: dict, repo: str, gouge: str, cache: Cache | None = None) -> dict:
    """{sweep name: [Point]} for every sweep of the preset."""
    cache = cache or Cache(None)
    scene = os.path.join(repo, preset["scene"])
    def point_sets(grids):
        for grid in grids:
            for values in expand_grid(grid):
                sets = dict(preset["set"])
                sets.update(values)
                yield {k: _fmt(v) for k, v in sets.items()}

    cache.prefetch(gouge, scene, [st for grids in preset["sweeps"].values() for st in point_sets(grids)])
    out = {}
    for sname, grids in preset["sweeps"].items():
        pts, seen = [], set()
        for sets in point_sets(grids):
                res = cache.get(gouge, scene, sets)
                name = point_name(res)
                if name not in seen:
                    seen.add(name)
                    pts.append(Point(name, scene, sets, res))
        out[sname] = pts
    cache.save()
    return out


# ---- cost model --------------------------------------------------------------------------

def load_rates(path: str) -> dict:
    with open(path) as f:
        return yaml.safe_load(f)


def _interp_log(table: dict, n: float) -> float:
    xs = sorted(float(k) for k in table)
    ys = [float(table[k] if k in table else table[int(k)]) for k in xs]
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    t = math.log(n)
    if t <= lx[0]:
        return ys[0]
    if t >= lx[-1]:
        return ys[-1]
    for i in range(len(lx) - 1):
        if lx[i] <= t <= lx[i + 1]:
            w = (t - lx[i]) / (lx[i + 1] - lx[i])
            return math.exp(ly[i] + w * (ly[i + 1] - ly[i]))
    return ys[-1]


def resolved_dict(resolved: str) -> dict:
    import tomllib
    return tomllib.loads(resolved)


def estimate(point: Point, rates: dict) -> dict:
    """Steps, particle-steps and one-thread seconds of a point, from the measured rates.
    t_c scales as sqrt(m/k_n) = d_small sqrt(Delta) (same restitution and laws as the
    reference run); preparation takes the measured time per N; shearing (transient +
    measure) strain / (I dt) steps."""
    s = resolved_dict(point.resolved)
    n = s["particles"]["n"]
    delta = s["contact"]["delta"]
    ratio = s["particles"]["size_ratio"]
    ref = rates["t_c_reference"]
    d_small = 2.0 / (1.0 + ratio)
    d_small_ref = 2.0 / (1.0 + ref["size_ratio"])
    t_c = ref["t_c"] * (d_small / d_small_ref) * math.sqrt(delta / ref["delta"])
    dt = s["run"]["dt_over_tc"] * t_c
    strain = s["run"]["strain_transient"] + s["run"]["strain_measure"]
    steps_shear = strain / (s["drive"]["inertial_number"] * dt)
    steps_prep = _interp_log(rates["prepare_time"], n) / dt
    steps = steps_shear + steps_prep
    ps = steps * n
    rate = _interp_log(rates["particle_steps_per_second"], n)
    # forcing.mode = "bulk" draws 2N normal numbers per step on one thread (rates.yaml)
    mode = s.get("forcing", {}).get("mode", "none")
    rate /= float((rates.get("forcing_cost_factor") or {}).get(mode, 1.0))
    seconds = ps / rate
    return dict(steps=steps, particle_steps=ps, seconds=seconds, n=n,
                mem_mb=int(rates["memory_mb"]["base"] + rates["memory_mb"]["per_1000_disks"] * n / 1000))
