# ringsim workflow configuration: REDUCED CI CONFIGURATION -- NOT PAPER QUALITY.
#
# Runs every rule of the workflow (steady states, transport coefficients, Table II, the
# large-box overstability runs, every table and figure and the beta_cr comparison) in a
# few minutes on 2 cores, with N = 300 particles, 4 + 12 orbits per steady run and three
# tau values for Omega_z/Omega = 1.0 and 3.6. Its numbers are NOT paper quality: the
# products say so (provenance comment / figure footer) and go to results/figures/, never
# to the committed figures/.
#   snakemake --cores 2 --configfile config/ci.yaml
# Every key the schema requires is set here: nothing is filled in from config/config.yaml.

run_label: "ci-reduced (N=300, 12 orbits, 3 tau) -- NOT paper quality"
paper_quality: false

steady:
  omegaz: [1.0, 3.6]
  tau: [0.25, 0.5, 1.0]
  n: 300
  orbits: 12
  relax: 4
  block_orbits: 2
  seeds: [1, 2]
  law: bridges
  vc_ratio: 1.0

table1:
  omegaz: [3.6, 1.0]
  tau: [0.25, 1.0]

transport:
  omegaz: [1.0, 3.6]
  tau: [0.5, 1.0]
  n: 300
  seeds: [1]
  bulk: {relax: 2, orbits: 6, amplitude: 2.0, kick_every: 2}
  heat: {relax: 2, orbits: 6, amplitude: 0.2, block_orbits: 2}
  tderiv: {relax: 2, steady_orbits: 2, perturbations: 2, cycle_orbits: 1, factors: [0.7, 1.3]}

table2:
  tau: 1.0
  omegaz: [3.6]
  vc_ratio: [1.0, 5.0]
  steady_tau: [0.75, 1.0, 1.25]

examples:
  bulk: {omegaz: 3.6, tau: 0.5}
  heat: {omegaz: 3.6, tau: 0.5}
  tderiv: {omegaz: 3.6, tau: 1.0}

# Analysis choices of the products (no simulation depends on them).
analysis:
  zeta_variant: smoothed          # bulk viscosity: smoothed (the estimate) or plain
  betacr_band: {samples: 10, seed: 1}   # beta_cr bands: coefficient tables sampled within their errors (10: the rule runs, bands are coarse)

overstability:
  ly: 12
  relax: 1
  seed: 1
  kmax: 7
  surveys:
    - {omegaz: 3.6, tau: [0.5, 1.0], lx: 60, orbits: 4}
  fig02c: {omegaz: 3.6, tau: 1.0, lx: 60, orbits: 4}
  fig03: {omegaz: 3.6, tau: 1.0, lx: 120, orbits: 3}
  fig04b: {omegaz: [1.0, 3.6], tau: 1.0, lx: 60, orbits: 4}

selfgravity:                 # tiny patches (2 x 1 lambda_cr), seconds each
  tau: 1.4
  r_rho: 450
  lx_lambda: 2
  ly_lambda: 1
  relax: 0.5
  orbits: 1
  seed: 1
  frames_per_orbit: 100
  fig01: {rho: [225, 450]}
  fig04a: {rho: [225, 450]}
  fig02ab: {rho: 225}
  fig03: {rho: 225, lx_lambda: 4, orbits: 1}
  fig05: {rho: 225, tau: [1.0, 1.4], vc_ratio: [1.0, 5.0], lx_lambda: 2, orbits: 1, size_distribution: {tau: 1.4, vc_ratio: [1.0], epsilon: []}}
  elastic_below: 1.0          # constant eps_n: elastic below v_B, as in Bridges' law (no collapse)
  contact_time_s: 0.05        # constant eps_n: impacts within 0.05 s of a partner's last are elastic (TC model; ~ a metre-sized ice impact)
  sizes: {r_min: 0.5, r_max: 4.0, q: 3}   # r_max 4 m: the tiny box must be >= 12 r_max
  gravity_cut: {rho: [450], orbits: 1, rcut_lambda: 0.5}
  fig04b: {rho: 225}
  wake_history: {rho: [450], every: 0.5}   # the wakes' pitch and wavelength per snapshot

resources:
  simulate: {threads: 1, mem_mb: 2000, runtime: 30}
  measure: {threads: 1, mem_mb: 1000, runtime: 10}
  combine: {threads: 1, mem_mb: 1000, runtime: 10}
  transport: {threads: 1, mem_mb: 2000, runtime: 30}
  overstability: {threads: 1, mem_mb: 4000, runtime: 30}
  paper: {threads: 1, mem_mb: 1000, runtime: 10}
