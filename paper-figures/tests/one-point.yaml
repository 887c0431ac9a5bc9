# One tiny point (N = 32, strain 0.05 + 0.1): the Slurm profile test submits it through a
# stand-in sbatch.
scene: scenes/default.toml
set:
  particles.n: 32
  run.strain_transient: 0.05
  run.strain_measure: 0.1
  run.sample_every: 0.01
  measure.blocks: 2
sweeps:
  one:
    - drive.inertial_number: [3.0e-2]
      contact.delta: [1.0e-2]
figures:
  fig2a: {sweeps: [one]}
