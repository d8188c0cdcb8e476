# ringsim workflow configuration: SLURM TEST -- NOT PAPER QUALITY.
#
# The smallest run of Table I that exercises the SLURM profile in scripts/slurm-local.sh
# (a one-node SLURM on localhost): two steady runs (N = 300, Omega_z/Omega = 3.6, tau =
# 0.5 and 1.0) and one bulk, heat and tderiv run each at tau = 1.0. The heat run is long
# on purpose (scripts/slurm-local.sh sets its orbits, 5000 here, to last about 140 s on
# the machine it runs on, timed before the runs) and the transport rules get a
# 1-minute time limit in their first attempt, so SLURM stops it with SIGTERM (60-90 s:
# slurmctld checks the limits every 30 s): it writes its checkpoint, and its retry
# (10 min) resumes and finishes. Only Table I is made:
#   snakemake --profile workflow/profiles/slurm --configfile config/slurm-test.yaml \
#       results/figures/table1.csv
# Every key the schema requires is set (the table2/examples/overstability/selfgravity
# entries are valid but not run).

run_label: "slurm-test (N=300, 2 steady + 3 transport runs) -- NOT paper quality"
paper_quality: false

steady:
  omegaz: [3.6]
  tau: [0.5, 1.0]
  n: 300
  orbits: 8
  relax: 2
  block_orbits: 2
  seeds: [1]
  law: bridges
  vc_ratio: 1.0

table1:
  omegaz: [3.6]
  tau: [0.5, 1.0]

transport:
  omegaz: [3.6]
  tau: [1.0]
  n: 300
  seeds: [1]
  bulk: {relax: 2, orbits: 6, amplitude: 2.0, kick_every: 2}
  heat: {relax: 2, orbits: 5000, amplitude: 0.2, block_orbits: 100}
  tderiv: {relax: 2, steady_orbits: 2, perturbations: 2, cycle_orbits: 1, factors: [0.7, 1.3]}

table2:
  tau: 1.0
  omegaz: [3.6]
  vc_ratio: [1.0]
  steady_tau: [1.0]

examples:
  bulk: {omegaz: 3.6, tau: 1.0}
  heat: {omegaz: 3.6, tau: 1.0}
  tderiv: {omegaz: 3.6, tau: 1.0}

# Analysis choices of the products (no simulation depends on them).
analysis:
  zeta_variant: smoothed          # bulk viscosity: smoothed (the estimate) or plain
  betacr_band: {samples: 20, seed: 1}   # beta_cr bands: coefficient tables sampled within their errors

overstability:
  ly: 12
  relax: 1
  seed: 1
  kmax: 7
  surveys:
    - {omegaz: 3.6, tau: [1.0], lx: 60, orbits: 4}
  fig02c: {omegaz: 3.6, tau: 1.0, lx: 60, orbits: 4}
  fig03: {omegaz: 3.6, tau: 1.0, lx: 60, orbits: 4}
  fig04b: {omegaz: [3.6], tau: 1.0, lx: 60, orbits: 4}

selfgravity:                 # valid, not run (as in config/ci.yaml)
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
  wake_history: {rho: [450], every: 0.5}

resources:
  simulate: {threads: 1, mem_mb: 1000, runtime: 10}
  measure: {threads: 1, mem_mb: 1000, runtime: 10}
  combine: {threads: 1, mem_mb: 1000, runtime: 10}
  transport: {threads: 1, mem_mb: 1000, runtime: [1, 10]}   # the heat run hits 1 min once
  overstability: {threads: 1, mem_mb: 2000, runtime: 10}
  paper: {threads: 1, mem_mb: 1000, runtime: 10}
