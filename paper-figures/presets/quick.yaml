# quick: every simulation figure, qualitatively like the paper's, in about half an hour on
# 2 cores (measured: paper-figures/README.md). Small systems (N = 64-256), Δ = 1e-2-1e-4,
# I = 2e-4-3e-2, strain 0.5 + 1.5 per point, two seeds for the μ(I) curves. Not enough for
# the paper's hysteresis (its verdicts say what would be).
scene: scenes/default.toml
set:
  particles.n: 64
  run.strain_transient: 0.5
  run.strain_measure: 1.5
  run.sample_every: 0.01
  measure.blocks: 6
sweeps:
  chi:                                   # Fig. 2, 4, 5, 6a: χ, P(x), R, L_T against I/Δ^{1/4}
    - particles.n: [128]
      contact.delta: [1.0e-2, 1.0e-3, 1.0e-4]
      drive.inertial_number: [3.0e-2, 1.0e-2, 3.0e-3, 1.0e-3]
  mu_delta:                              # Fig. 1b, A.1a: μ(I) at fixed N, Δ varied
    - particles.n: [64]
      contact.delta: [1.0e-2, 1.0e-3]
      particles.seed: [1, 2]
      drive.inertial_number: [2.0e-4, 6.0e-4, 2.0e-3, 6.0e-3, 2.0e-2]
  mu_N:                                  # Fig. 1c, A.1a: μ(I) at fixed Δ, N varied
    - particles.n: [32, 64, 128]
      contact.delta: [1.0e-3]
      particles.seed: [1, 2]
      drive.inertial_number: [2.0e-4, 6.0e-4, 2.0e-3, 6.0e-3, 2.0e-2]
  frictionless:                          # Fig. A.1b, A.2: μ_p = 0
    - contact.mu_p: [0.0]
      particles.n: [64, 128]
      contact.delta: [1.5848931924611134e-3]
      drive.inertial_number: [2.0e-4, 6.0e-4, 2.0e-3, 6.0e-3, 2.0e-2]
    - contact.mu_p: [0.0]
      particles.n: [64]
      contact.delta: [1.0e-2]
      drive.inertial_number: [2.0e-4, 6.0e-4, 2.0e-3, 6.0e-3, 2.0e-2]
  mu_p:                                  # Fig. A.3a: μ_c against μ_p
    - contact.mu_p: [0.0, 0.1, 0.2, 0.3, 0.5, 0.8]
      contact.delta: [1.0e-2]
      drive.inertial_number: [1.0e-3]
  chi_N:                                 # Fig. A.3b, A.4: χ(I) for several N (the paper: Δ = 10^-3.8)
    - particles.n: [32, 64, 128, 256]       # five I per N: the Eq. A.1 fit has 4 parameters
      contact.delta: [1.0e-3]
      drive.inertial_number: [3.0e-2, 1.0e-2, 3.0e-3, 1.0e-3, 3.0e-4]
  noise:                                 # the noise figure (not in the paper): mu(I) under bulk forcing
    # V/Delta = 0.03-1 at Delta = 1e-3, 0.1-1 at 1e-4 (V = 3e-5 and 1e-4 at both: fixed V and fixed
    # V/Delta both tested); V = 0 is the unforced run (the noise_ref sweep's points). The smallest I
    # of each Delta only where it is needed: mu(I -> 0) at V/Delta = 0.1 (Delta = 1e-3), and the
    # bracket of I_dagger from below (I_dagger ~ 4e-3 at V/Delta = 0.1, Delta = 1e-4).
    - particles.n: [128]
      contact.delta: [1.0e-3]
      forcing.mode: [bulk]
      forcing.V: [1.0e-4]
      particles.seed: [1, 2]
      zip: &noise_I3
        - {drive.inertial_number: 3.0e-4, run.strain_measure: 3.0}
        - {drive.inertial_number: 1.0e-3, run.strain_measure: 3.0}
        - {drive.inertial_number: 3.0e-3, run.strain_measure: 4.0}
        - {drive.inertial_number: 1.0e-2, run.strain_measure: 4.0}
        - {drive.inertial_number: 3.0e-2, run.strain_measure: 4.0}
        - {drive.inertial_number: 1.0e-1, run.strain_measure: 4.0}
    - particles.n: [128]
      contact.delta: [1.0e-3]
      forcing.mode: [bulk]
      forcing.V: [3.0e-5, 3.0e-4, 1.0e-3]   # V/Delta = 1 at I = 3e-4: the bulk did not flow (seed 2), left out
      particles.seed: [1, 2]
      zip:
        - {drive.inertial_number: 1.0e-3, run.strain_measure: 3.0}
        - {drive.inertial_number: 3.0e-3, run.strain_measure: 4.0}
        - {drive.inertial_number: 1.0e-2, run.strain_measure: 4.0}
        - {drive.inertial_number: 3.0e-2, run.strain_measure: 4.0}
        - {drive.inertial_number: 1.0e-1, run.strain_measure: 4.0}
    - particles.n: [128]
      contact.delta: [1.0e-4]
      forcing.mode: [bulk]
      forcing.V: [1.0e-5]
      particles.seed: [1, 2]
      zip: &noise_I4
        - {drive.inertial_number: 1.0e-3, run.strain_measure: 2.0}
        - {drive.inertial_number: 3.0e-3, run.strain_measure: 3.0}
        - {drive.inertial_number: 1.0e-2, run.strain_measure: 4.0}
        - {drive.inertial_number: 3.0e-2, run.strain_measure: 4.0}
        - {drive.inertial_number: 1.0e-1, run.strain_measure: 4.0}
    - particles.n: [128]
      contact.delta: [1.0e-4]
      forcing.mode: [bulk]
      forcing.V: [3.0e-5, 1.0e-4]
      particles.seed: [1, 2]
      zip:
        - {drive.inertial_number: 3.0e-3, run.strain_measure: 3.0}
        - {drive.inertial_number: 1.0e-2, run.strain_measure: 4.0}
        - {drive.inertial_number: 3.0e-2, run.strain_measure: 4.0}
        - {drive.inertial_number: 1.0e-1, run.strain_measure: 4.0}
  noise_ref:                             # V = 0 of the noise figure; its gouge report calibrates the theory
    - particles.n: [128]
      contact.delta: [1.0e-3]
      particles.seed: [1, 2]
      zip: *noise_I3
    - particles.n: [128]
      contact.delta: [1.0e-4]
      particles.seed: [1, 2]
      zip: *noise_I4
  noise_Q:                               # one more restitution (changes Q) at V/Delta = 0.1, Delta = 1e-3
    - particles.n: [128]
      contact.delta: [1.0e-3]
      contact.restitution: [0.9]
      particles.seed: [1, 2]
      zip: &noise_IQ
        - {drive.inertial_number: 1.0e-3, run.strain_measure: 3.0}
        - {drive.inertial_number: 3.0e-3, run.strain_measure: 4.0}
        - {drive.inertial_number: 1.0e-2, run.strain_measure: 4.0}
        - {drive.inertial_number: 3.0e-2, run.strain_measure: 4.0}
        - {drive.inertial_number: 1.0e-1, run.strain_measure: 4.0}
    - particles.n: [128]
      contact.delta: [1.0e-3]
      contact.restitution: [0.9]
      forcing.mode: [bulk]
      forcing.V: [1.0e-4]
      particles.seed: [1, 2]
      zip: *noise_IQ
  snapshot:                              # the snapshot figure (not in the paper)
    - particles.n: [256]
      contact.delta: [1.0e-3]
      drive.inertial_number: [1.0e-2]
      snapshot.count: [4]
figures:
  fig1a: {calibrate: chi}
  fig1d: {calibrate: chi}
  fig6b: {calibrate: chi}
  fig1b: {sweeps: [mu_delta]}
  fig1c: {sweeps: [mu_N]}
  fig2a: {sweeps: [chi]}
  fig2b: {sweeps: [chi], reports: [chi], calibrate: chi}
  fig4a: {sweeps: [chi], reports: [chi]}
  fig4b: {sweeps: [chi], reports: [chi]}
  fig5a: {sweeps: [chi]}
  fig5b: {sweeps: [chi], reports: [chi]}
  fig6a: {sweeps: [chi], reports: [chi]}
  figA1a: {sweeps: [mu_delta, mu_N]}
  figA1b: {sweeps: [frictionless]}
  figA2a: {sweeps: [frictionless], select: {contact.delta: 1.5848931924611134e-3}}
  figA2b: {sweeps: [frictionless], select: {particles.n: 64}}
  figA3a: {sweeps: [mu_p]}
  figA3b: {sweeps: [chi_N], reports: [chi_N]}
  figA4a: {sweeps: [chi_N], reports: [chi_N]}
  figA4b: {sweeps: [chi_N], reports: [chi_N]}
  snapshot: {sweeps: [snapshot]}
  noise: {sweeps: [noise, noise_ref, noise_Q], reports: [noise_ref], calibrate: noise_ref}
