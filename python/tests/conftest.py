"""Shared helpers of the Python tests: the gouge binary (GOUGE_BINARY, set by ctest) run on the
same input as the module, and a tiny scene."""
import os
import subprocess

import numpy as np
import pytest

GOUGE = os.environ.get("GOUGE_BINARY", "gouge")
SOURCE = os.environ.get("GOUGE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))

# 64 disks, 0.3 strain in all (as tests/system/cli_shear.cpp): about a second.
TINY_SCENE = """
[particles]
n = 64
seed = 7
[contact]
delta = 1e-2
[drive]
mode = "lees-edwards"
control = "pressure"
inertial_number = 0.05
[run]
strain_transient = 0.1
strain_measure = 0.2
sample_every = 0.02
"""

TINY_DICT = {"particles": {"n": 64, "seed": 7}, "contact": {"delta": 1e-2},
             "drive": {"mode": "lees-edwards", "control": "pressure", "inertial_number": 0.05},
             "run": {"strain_transient": 0.1, "strain_measure": 0.2, "sample_every": 0.02}}


def gouge_cli(*args, check=True):
    """Runs the gouge binary; returns (status, stdout, stderr)."""
    r = subprocess.run([GOUGE, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"gouge {' '.join(map(str, args))} failed ({r.returncode}):\n{r.stderr}")
    return r.returncode, r.stdout, r.stderr


def cli_table(*args):
    """`gouge theory ...` CSV on stdout as {column: array}."""
    _, out, _ = gouge_cli("theory", *args)
    data = np.genfromtxt(out.splitlines(), delimiter=",", names=True)
    return {n: np.atleast_1d(data[n]) for n in data.dtype.names}


@pytest.fixture
def tiny_scene_file(tmp_path):
    p = tmp_path / "tiny.toml"
    p.write_text(TINY_SCENE)
    return p
