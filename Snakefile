# ringsim: reproduction of Salo, Schmidt & Spahn (2001), Icarus 153, 295-315.
#
#   snakemake --cores 2 --configfile config/ci.yaml     # reduced CI run (not paper quality)
#   snakemake --profile workflow/profiles/slurm         # full paper statistics on SLURM
#   snakemake figures/fig11.pdf                         # one product (and what it needs)
#   snakemake --configfile config/ci.yaml --report report.html   # after a run: the report
#
# The config is validated against workflow/schemas/config.schema.yaml before any job.
# Without --configfile the workflow runs config/config.yaml; with one it runs that file
# alone (nothing is filled in from config/config.yaml: see workflow/rules/common.smk).


include: "workflow/rules/common.smk"
include: "workflow/rules/steady.smk"
include: "workflow/rules/transport.smk"
include: "workflow/rules/overstability.smk"
include: "workflow/rules/paper.smk"
include: "workflow/rules/transport_products.smk"
include: "workflow/rules/overstability_products.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/selfgravity.smk"
include: "workflow/rules/report.smk"


onstart:
    # every kernel compiled once, here, before parallel jobs load them: numba's cache is not
    # safe for jobs that fill it at once (ringsim compile-kernels --help)
    shell("python -m ringsim compile-kernels")


rule all:
    default_target: True
    input:
        all_targets(),
        report_targets(),
