# tiny: seconds per point, for CI and for trying the pipeline (not physics: N = 64, strain 0.4).
# A preset: a base scene, keys set for every point, sweeps (lists of grids; a grid is the
# product of its key lists times its optional `zip` entries), and the figures made from them.
# Copy this file to presets/NAME.yaml to make your own preset (paper-figures/README.md).
scene: scenes/default.toml
set:
  particles.n: 64
  run.strain_transient: 0.2
  run.strain_measure: 0.4
  measure.blocks: 4
sweeps:
  chi:
    - contact.delta: [1.0e-2, 1.0e-3]
      drive.inertial_number: [3.0e-2, 1.0e-2, 3.0e-3]
figures:
  fig2b: {sweeps: [chi], reports: [chi], calibrate: chi}
