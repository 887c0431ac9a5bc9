"""gouge from Python: DEM shear runs, the mean-field theory and the fits of DeGiuli & Wyart,
"Friction law and hysteresis in granular materials" (PNAS 2017), without the command line.

    import gouge
    scene = gouge.Scene.load("scenes/default.toml", overrides={"particles.n": 200})
    run = gouge.shear(scene, "run.h5")             # as `gouge shear ... --out run.h5`
    run["summary"]["mu"]["value"]                  # mu = <sigma_xy>/<sigma_yy>
    sweep = gouge.read_sweep("runs/")              # every run file of a folder, as arrays
    gouge.theory.closure(np.logspace(-6, -1, 10**6), Delta=1e-4)["chi"]   # Eqs. 4, 5, 8
    gouge.fits.power_law(x, y, sigma)["exponent"]

Contents
    Scene, shear        scenes (docs/scene.md) and runs (docs/schema.md)
    read_run, read_sweep  run files into dicts of numbers and numpy arrays (the C++ reader)
    theory              every `gouge theory` solver, vectorised over numpy arrays
    fits                power law, collapse, the chi fit form (Eq. A.1), the report
    ConfigError, NumericalError, IoError   the exceptions (messages as the CLI prints them)

Units everywhere (docs/units.md): mean diameter D = 1, areal density rho = 1, pressure
p = 1; so k_n = 1/Delta, time is in D sqrt(rho/p) and the inertial number I equals the shear
rate gammadot. Equations are cited by the paper's printed numbers. More: docs/python.md.
"""
from ._core import (ConfigError, IoError, NumericalError, Scene, __version__, git_describe,
                    shear, supported_schema_version)
from .runs import read_run, read_sweep
from . import theory, fits

__all__ = ["Scene", "shear", "read_run", "read_sweep", "theory", "fits",
           "ConfigError", "NumericalError", "IoError", "__version__", "git_describe",
           "supported_schema_version"]
