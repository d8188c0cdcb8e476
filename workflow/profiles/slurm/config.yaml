# Snakemake (>= 8) profile for SLURM clusters (snakemake-executor-plugin-slurm).
#
#   pip install -e ".[cluster]"                  # snakemake + snakemake-executor-plugin-slurm
#   export RINGSIM_SLURM_ACCOUNT=abc123          # sbatch --account (required)
#   export RINGSIM_SLURM_PARTITION=standard      # sbatch --partition (required)
#   snakemake --profile workflow/profiles/slurm -n       # dry run: checks both are set
#   snakemake --profile workflow/profiles/slurm          # the paper (config/config.yaml)
#
# Per-job resources come from the workflow, not from here (workflow/rules/common.smk):
#   runtime       minutes; `runtime: auto` in the config's resources: section (the full
#                 config's simulation rules) is the cost model of benchmarks/workflow_cost.py
#                 for that job (its omegaz, tau, N and orbits) x 3, at least 10 min
#   mem_mb        the config's resources.<kind>.mem_mb (measured peak RSS: about 350 MB
#                 for an N = 1000 run and for an N = 5200 large-box run)
#   cpus_per_task the rule's threads (resources.<kind>.threads; the engine is serial)
# and runtime and mem_mb double with every attempt. A simulation still running at its
# time limit gets SIGTERM from SLURM, writes OUT.ckpt.npz at the end of the current
# 0.05-orbit interval and exits; its retry (retries: below) resumes from that checkpoint.
# The combine and paper-product rules are localrules (they run on the submitting host).
executor: slurm
jobs: 150                       # simulations in the queue at once
max-jobs-per-second: 5
latency-wait: 120               # shared file system lag before outputs are visible
retries: 2                      # attempt 2 and 3 resume from the checkpoint (2x, 3x runtime)
rerun-incomplete: true
keep-going: true
printshellcmds: true
default-resources:
  # "$VAR" is expanded by Snakemake when the resource is evaluated; an unset variable is
  # an error before any job is submitted (dry runs included)
  slurm_account: "$RINGSIM_SLURM_ACCOUNT"
  slurm_partition: "$RINGSIM_SLURM_PARTITION"
  cpus_per_task: "threads"
  mem_mb: 1000
  runtime: 30
