"""Shared Python helper of paper-figures/ and notebooks/: read gouge run files (h5py),
combine seeds, expand sweeps, call `gouge theory`, draw and judge the paper's figures.

Units are gouge's (docs/units.md): D = 1, rho = 1, p = 1, so k_n = 1/Delta and I = gammadot.
"""
from .runs import Run, load_runs, combine_seeds, group_by  # noqa: F401
