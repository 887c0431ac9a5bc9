# tiny: seconds per point, for CI and for trying the pipeline (not physics: N = 32-64,
# strain 0.2 + 0.4). It makes every figure, so ctest exercises every figure's code.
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
  chi_N:
    - particles.n: [32, 64]
      contact.delta: [1.0e-3]
      drive.inertial_number: [3.0e-2, 1.0e-2, 3.0e-3]
  frictionless:
    - contact.mu_p: [0.0]
      contact.delta: [1.0e-2]
      drive.inertial_number: [3.0e-2, 1.0e-2, 3.0e-3]
  mu_p:
    - contact.mu_p: [0.0, 0.3]
      contact.delta: [1.0e-2]
      drive.inertial_number: [3.0e-3]
  snapshot:                              # the snapshot figure (not in the paper)
    - contact.delta: [1.0e-3]
      drive.inertial_number: [1.0e-2]
      snapshot.count: [2]
  noise:                                 # the noise figure (not in the paper): V/Delta = 0.3, 1
    - particles.n: [32]
      contact.delta: [1.0e-2]
      forcing.mode: [bulk]
      forcing.V: [3.0e-3, 1.0e-2]
      drive.inertial_number: [1.0e-1, 3.0e-2, 1.0e-2]
  noise_ref:                             # V = 0 of the noise figure
    - particles.n: [32]
      contact.delta: [1.0e-2]
      drive.inertial_number: [1.0e-1, 3.0e-2, 1.0e-2]
figures:
  fig1b: {sweeps: [chi]}
  fig1c: {sweeps: [chi_N]}
  fig2a: {sweeps: [chi]}
  fig2b: {sweeps: [chi], reports: [chi], calibrate: chi}
  fig4a: {sweeps: [chi], reports: [chi]}
  fig4b: {sweeps: [chi], reports: [chi]}
  fig5a: {sweeps: [chi]}
  fig5b: {sweeps: [chi], reports: [chi]}
  fig6a: {sweeps: [chi], reports: [chi]}
  figA1a: {sweeps: [chi, chi_N]}
  figA1b: {sweeps: [frictionless]}
  figA2a: {sweeps: [frictionless], select: {contact.delta: 1.0e-2}}
  figA2b: {sweeps: [frictionless], select: {particles.n: 64}}
  figA3a: {sweeps: [mu_p]}
  figA3b: {sweeps: [chi_N], reports: [chi_N]}
  figA4a: {sweeps: [chi_N], reports: [chi_N]}
  figA4b: {sweeps: [chi_N], reports: [chi_N]}
  snapshot: {sweeps: [snapshot]}
  noise: {sweeps: [noise, noise_ref], reports: [noise_ref], calibrate: noise_ref}
