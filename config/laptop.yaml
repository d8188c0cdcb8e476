# ringsim workflow configuration: "laptop" statistics (a few CPU-hours on 2 cores).
#
# The paper's steady-state experiment at reduced statistics: N = 1000 particles, 15 + 45
# orbits per run, two seeds, tau up to 4 for Omega_z/Omega = 1.0, 2.0, 3.6. This is the
# configuration whose products are committed under figures/ (see each file's header).
# The full-statistics configuration is config/config.yaml (cluster-sized).
#   snakemake --cores all --configfile config/laptop.yaml
# Every key is set here: Snakemake merges a --configfile over config/config.yaml.

run_label: "laptop (N=1000, 45 orbits averaged, 2 seeds)"
paper_quality: true

steady:
  omegaz: [1.0, 2.0, 3.6]
  tau: [0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0]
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

resources:
  simulate: {threads: 1, mem_mb: 2000, runtime: 120}
  measure: {threads: 1, mem_mb: 2000, runtime: 10}
  combine: {threads: 1, mem_mb: 2000, runtime: 10}
  paper: {threads: 1, mem_mb: 2000, runtime: 10}
