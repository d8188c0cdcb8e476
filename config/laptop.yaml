# ringsim workflow configuration: "laptop" statistics (a few CPU-hours on 2 cores).
#
# The paper at reduced statistics: steady states with N = 1000 particles, 15 + 45 orbits,
# two seeds, tau up to 5 for Omega_z/Omega = 1.0, 2.0, 3.6; transport runs with two seeds;
# the large-box onset surveys (100 orbits at Omega_z/Omega = 3.6, 500 at 1.0). This is the
# configuration whose products are committed under figures/ (see each file's header).
# About 2.9 CPU-hours (benchmarks/workflow_cost.py).
# The full-statistics configuration is config/config.yaml (cluster-sized).
#   snakemake --cores all --configfile config/laptop.yaml
# Every key the schema requires is set here: nothing is filled in from config/config.yaml.

run_label: "laptop (N=1000; steady 45 orbits x 2 seeds; transport 2 seeds: bulk and heat 200 orbits, tderiv 8 x 3 orbits)"
paper_quality: true

steady:
  omegaz: [1.0, 2.0, 3.6]
  tau: [0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]  # the full grid
  n: 1000
  orbits: 45
  relax: 15
  block_orbits: 5
  seeds: [1, 2]
  law: bridges
  vc_ratio: 1.0

table1:
  omegaz: [3.6, 2.0, 1.0]
  tau: [0.25, 0.5, 1.0, 1.5, 2.0]

# Transport coefficients (docs §5.2-5.4): two seeds per point (errors include their scatter).
transport:
  omegaz: [1.0, 2.0, 3.6]
  tau: [0.25, 0.5, 1.0, 1.5, 2.0]
  extra:  # the Omega_z/Omega = 1.0 overstability survey needs the coefficients at tau 3-5
    - {omegaz: 1.0, tau: [3.0, 4.0, 5.0]}
  n: 1000
  seeds: [1, 2]
  bulk: {relax: 10, orbits: 200, amplitude: 2.0, kick_every: 5}
  heat: {relax: 10, orbits: 200, amplitude: 0.2, block_orbits: 5}
  tderiv:
    relax: 10
    steady_orbits: 10
    perturbations: 8
    cycle_orbits: 3
    factors: [0.5, 0.65, 0.8, 0.95, 1.1, 1.25, 1.4, 1.55, 1.7, 1.85, 2.0]

table2:
  tau: 1.0
  omegaz: [1.0, 3.6]
  vc_ratio: [1.0, 5.0]
  steady_tau: [0.75, 1.0, 1.5]

examples:
  bulk: {omegaz: 3.6, tau: 0.5}
  heat: {omegaz: 3.6, tau: 0.5}
  tderiv: {omegaz: 3.6, tau: 1.0}

# Analysis choices of the products (no simulation depends on them).
analysis:
  zeta_variant: smoothed          # bulk viscosity: smoothed (the estimate) or plain
  betacr_band: {samples: 100, seed: 1}   # beta_cr bands: coefficient tables sampled within their errors

# Large boxes (docs §6.1), L_y = 20 r (the paper's self-gravity boxes are wider).
overstability:
  ly: 20
  relax: 5
  seed: 1
  kmax: 30
  surveys:
    - {omegaz: 3.6, tau: [0.6, 0.7, 0.8, 0.9, 1.0, 1.2], lx: 310, orbits: 100}
    - {omegaz: 1.0, tau: [3.0, 4.0, 5.0], lx: 310, orbits: 500}
  fig02c: {omegaz: 3.6, tau: 1.4, lx: 583, orbits: 100}
  fig03: {omegaz: 3.6, tau: 1.4, lx: 1166, orbits: 25}
  fig04b: {omegaz: [1.0, 2.0, 3.6], tau: 1.4, lx: 583, orbits: 100}

# Self-gravity (docs §6.2): the main series (Figs. 1, 2a/b, 4a, 4b) in the paper's box,
# 10 x 4 lambda_cr = 585 m x 234 m (wide_box), 50 orbits after the seed (the paper's Fig. 1
# time; its Figs. 2a/b are after 100, config/config.yaml runs 200); N = 15,253 (rho = 225) to
# 61,011 (rho = 450). The size distributions of Fig. 5 keep the paper's radial extent and half
# its azimuthal one (10 x 2 lambda_cr, N = 25,047); the onset survey of Fig. 5 and the gravity
# cut a quarter of the paper's box (5 x 2 lambda_cr), for their cost.
selfgravity:
  tau: 1.4
  r_rho: 450
  lx_lambda: 10
  ly_lambda: 2
  # the paper's 4 lambda_cr for the main series: at rho = 450 its wakes (~lambda_cr, ~20 deg)
  # do not fit in 2 lambda_cr, and the waves then grow where the paper's are held down
  wide_box: {rho: [225, 300, 360, 450], ly_lambda: 4}
  relax: 5
  orbits: 50
  seed: 1
  frames_per_orbit: 100
  fig01: {rho: [225, 300, 360, 450]}
  fig04a: {rho: [225, 300, 450]}
  fig02ab: {rho: 300}
  fig03: {rho: 225, lx_lambda: 20, orbits: 20}
  # fig05.size_distribution: the paper's two size-distribution runs, Bridges' law and eps_n = 0.1;
  # the latter needs the contact-time model (contact_time_s below) against inelastic collapse
  fig05: {rho: 225, tau: [1.0, 1.2, 1.4, 1.6], vc_ratio: [1.0, 2.0, 5.0], lx_lambda: 5, orbits: 50, size_distribution: {tau: 1.4, vc_ratio: [1.0], epsilon: [0.1], lx_lambda: 10}}
  elastic_below: 1.0          # constant eps_n: elastic below v_B, as in Bridges' law (no collapse)
  contact_time_s: 0.05        # constant eps_n: impacts within 0.05 s of a partner's last are elastic (TC model; ~ a metre-sized ice impact)
  sizes: {r_min: 0.5, r_max: 5.0, q: 3}   # the paper's power law n(r) ∝ r^-3
  gravity_cut: {rho: [450], orbits: 30, rcut_lambda: 1.0, lx_lambda: 5}   # gravity from within one lambda_cr only (costly)
  fig04b: {rho: 300}              # the F_z-only curve of Fig. 4b
  wake_history: {rho: [450], every: 1.0}   # the wakes' pitch and wavelength every orbit (time means)

resources:
  simulate: {threads: 1, mem_mb: 2000, runtime: 120}
  measure: {threads: 1, mem_mb: 2000, runtime: 10}
  combine: {threads: 1, mem_mb: 2000, runtime: 10}
  transport: {threads: 1, mem_mb: 2000, runtime: 120}
  overstability: {threads: 1, mem_mb: 4000, runtime: 240}
  paper: {threads: 1, mem_mb: 2000, runtime: 10}
