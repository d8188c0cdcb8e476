# ringsim workflow configuration: the paper at full statistics (cluster-sized).
#
# Reproduces the steady-state experiment of Salo, Schmidt & Spahn (2001), Icarus 153, 295
# (docs §5.1): Table I's steady-state columns and Figs. 6, 11, 12.
# 3 Omega_z/Omega x 15 tau x 6 seeds = 270 runs of N = 1000 particles for 30 + 300 orbits.
# The box must stay narrower than the overstable wavelengths: at Omega_z/Omega = 3.6 and
# tau = 1-1.5 a square N = 4000 box (92-112 r) is linearly overstable (growth ~0.005 Omega,
# e-folding ~30 orbits), an N = 1000 box (46-56 r) is not.  Statistics come from seeds.
# Run on a cluster, e.g.  snakemake --profile workflow/profiles/slurm
# Validated against workflow/schemas/config.schema.yaml before any job starts.

run_label: "paper (full statistics)"
paper_quality: true

steady:
  omegaz: [1.0, 2.0, 3.6]          # Omega_z / Omega
  tau: [0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]
  n: 1000                          # particles per run (box side sqrt(N pi / tau))
  orbits: 300                      # orbits averaged after the relaxation
  relax: 30                        # orbits of relaxation (total run: relax + orbits)
  block_orbits: 10                 # block length for the standard errors [orbits]
  seeds: [1, 2, 3, 4, 5, 6]
  law: bridges                     # Bridges et al. (1984) eps_n(v_n)
  vc_ratio: 1.0                    # v_c / v_B

# Table I rows (steady-state columns); each value must also be in the steady grid.
table1:
  omegaz: [3.6, 2.0, 1.0]
  tau: [0.25, 0.5, 1.0, 1.5, 2.0]

# Per-rule resources (threads, mem_mb, runtime in minutes), used by the SLURM profile.
# Transport coefficients (docs §5.2-5.4); each value must also be in the steady grid.
transport:
  omegaz: [1.0, 2.0, 3.6]
  tau: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 4.0, 5.0]
  n: 1000
  seeds: [1, 2, 3, 4]
  bulk: {relax: 20, orbits: 200, amplitude: 2.0, kick_every: 5}
  heat: {relax: 20, orbits: 200, amplitude: 0.2, block_orbits: 10}
  tderiv:
    relax: 20
    steady_orbits: 30
    perturbations: 8
    cycle_orbits: 5
    factors: [0.5, 0.65, 0.8, 0.95, 1.1, 1.25, 1.4, 1.55, 1.7, 1.85, 2.0]

# Table II (docs §5.5): tau = 1, v_c/v_B = 1 and 5.
table2:
  tau: 1.0
  omegaz: [1.0, 3.6]
  vc_ratio: [1.0, 5.0]
  steady_tau: [0.75, 1.0, 1.25]

# Points of the example figures 7-10 (as in the paper).
examples:
  bulk: {omegaz: 3.6, tau: 0.5}
  heat: {omegaz: 3.6, tau: 0.5}
  tderiv: {omegaz: 3.6, tau: 1.0}

# Analysis choices of the products (no simulation depends on them).
analysis:
  zeta_variant: smoothed          # bulk viscosity: smoothed (the estimate) or plain
  betacr_band: {samples: 200, seed: 1}   # beta_cr bands: coefficient tables sampled within their errors

# Large-box overstability runs (docs §6.1) and the beta_cr comparison (docs §7).
overstability:
  ly: 20
  relax: 5
  seed: 1
  kmax: 30
  surveys:
    - {omegaz: 3.6, tau: [0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 1.0, 1.1, 1.2], lx: 310, orbits: 200}
    - {omegaz: 1.0, tau: [3.0, 4.0, 5.0], lx: 310, orbits: 500}
  fig02c: {omegaz: 3.6, tau: 1.4, lx: 583, orbits: 100}
  fig03: {omegaz: 3.6, tau: 1.4, lx: 1166, orbits: 25}
  fig04b: {omegaz: [1.0, 2.0, 3.6], tau: 1.4, lx: 583, orbits: 100}

# Self-gravity (docs §6.2): the paper's box (10 x 4 lambda_cr), 200 orbits after the seed.
selfgravity:
  tau: 1.4
  r_rho: 450
  lx_lambda: 10
  ly_lambda: 4
  relax: 5
  orbits: 200
  seed: 1
  frames_per_orbit: 100
  fig01: {rho: [225, 300, 360, 450]}
  fig04a: {rho: [225, 300, 450]}
  fig02ab: {rho: 300}
  fig03: {rho: 225, lx_lambda: 20, orbits: 20}
  # fig05.size_distribution: the paper's two size-distribution runs, Bridges' law and eps_n = 0.1;
  # the latter needs the contact-time model (contact_time_s below) against inelastic collapse
  fig05: {rho: 225, tau: [1.0, 1.2, 1.4, 1.6], vc_ratio: [1.0, 2.0, 5.0], lx_lambda: 10, orbits: 200, size_distribution: {tau: 1.4, vc_ratio: [1.0], epsilon: [0.1]}}
  elastic_below: 1.0          # constant eps_n: elastic below v_B, as in Bridges' law (no collapse)
  contact_time_s: 0.05        # constant eps_n: impacts within 0.05 s of a partner's last are elastic (TC model; ~ a metre-sized ice impact)
  sizes: {r_min: 0.5, r_max: 5.0, q: 3}   # the paper's power law n(r) ∝ r^-3
  gravity_cut: {rho: [450], orbits: 200, rcut_lambda: 1.0}  # gravity from within one lambda_cr only
  fig04b: {rho: 300}              # the F_z-only curve of Fig. 4b
  wake_history: {rho: [450], every: 2.0}   # the wakes' pitch and wavelength every 2 orbits (time means)

# runtime "auto": per job from the cost model (benchmarks/workflow_cost.py) x 3, at least
# 10 min; every runtime and mem_mb doubles in a retry, and a simulation that reaches its
# time limit writes a checkpoint on SIGTERM and resumes in the retry.
resources:
  simulate: {threads: 1, mem_mb: 1000, runtime: auto}
  measure: {threads: 1, mem_mb: 4000, runtime: 30}
  combine: {threads: 1, mem_mb: 4000, runtime: 15}
  transport: {threads: 1, mem_mb: 1000, runtime: auto}
  overstability: {threads: 1, mem_mb: 2000, runtime: auto}
  selfgravity: {threads: 1, mem_mb: 4000, runtime: auto}   # cost model incl. gravity kicks
  paper: {threads: 1, mem_mb: 4000, runtime: 15}
