# Snakemake (>= 8) executor profile for SLURM clusters.
#
#   pip install snakemake-executor-plugin-slurm      # the executor plugin (not a dependency)
#   snakemake --profile workflow/profiles/slurm                         # full paper config
#   snakemake --profile workflow/profiles/slurm --configfile config/ci.yaml
#
# Threads, mem_mb and runtime (minutes) of each rule come from the `resources:` section
# of the workflow config (config/config.yaml); the default-resources below apply to
# anything not set there. The combine and paper-product rules are localrules (they run
# on the submitting host). Set your account/partition here or on the command line, e.g.
#   snakemake --profile workflow/profiles/slurm --default-resources slurm_account=ABC123
executor: slurm
jobs: 150                       # simulations in the queue at once
max-jobs-per-second: 5
latency-wait: 120               # shared file system lag before outputs are visible
retries: 1                      # a timed-out run resumes from its checkpoint (2x runtime)
rerun-incomplete: true
keep-going: true
printshellcmds: true
default-resources:
  # slurm_account: "my_account"
  # slurm_partition: "standard"
  mem_mb: 2000
  runtime: 60
