# Measured costs the sweeps' estimates use (--dry-run core-hours, Slurm runtime and memory).
# Measured on this project's 2-core development machine (AMD EPYC, Debian 12), one thread,
# 2026-12-16, with other work running beside it (an idle core is faster: docs/performance.md
# has 2.8-3.8e7 particle-steps/s at N = 1000 on the bench scene):
#   gouge shear scenes/default.toml --set particles.n=N --set run.strain_transient=0.3 \
#     --set run.strain_measure=0.3 --set drive.inertial_number=1e-2 --set contact.delta=1e-3
# reading /info/particle_steps_per_second, /info/steps_prepare * /info/dt and the peak RSS.
# On a cluster, replace these by one such run there. Values between table entries are
# interpolated in log N; outside, the nearest entry is used.
particle_steps_per_second:   # N -> one-thread particle-steps/s of the whole run
  64: 5.6e6
  160: 6.3e6
  400: 6.0e6
  1000: 6.2e6
prepare_time:                # N -> time of the preparation (compression) [D sqrt(rho/p)]
  64: 29.6
  160: 43.0
  400: 56.5
  1000: 98.6
t_c_reference:               # /info/t_c of the runs above (bidisperse, e = 0.5, dt from t_c)
  t_c: 0.0448399
  delta: 1.0e-3
  size_ratio: 1.4
memory_mb:                   # peak RSS was 18 MB for N <= 1000; generous
  base: 256
  per_1000_disks: 64
slurm:                       # runtime requested = estimate * safety + pad [minutes]
  runtime_safety: 1.5
  runtime_pad_min: 10
