# What `snakemake --report report.html` (or report.zip) shows, besides the figures marked
# in the product rules (report_figure in common.smk): every table as an HTML page
# (reproduced beside published where the paper has the value), and the animation of the
# overstable waves. Captions: workflow/report/*.rst; categories: REPORT_SECTIONS.
#
#   results/report/{table}.html      table1_comparison, table1, table2, betacr
#   {PRODUCTS}/waves.gif             the animation (the fig02c run, with snapshots)
#   results/report/waves.html        the GIF in a page (the report shows no bare GIF)
#   results/overstability/snapshots/omegaz{oz}_tau{tau}_lx{lx}.nc
#       the fig02c run again with --snapshots (bit-identical evolution; the stored
#       particle positions make the top view)

localrules:
    waves,


for _name, _section in REPORT_TABLES.items():

    rule:
        name:
            f"report_{_name}"
        input:
            table=f"{PRODUCTS}/{_name}.csv",
            script=script("report_table.py"),
        output:
            html=report(
                f"results/report/{_name}.html",
                caption=f"../report/{_name}_table.rst",
                category=REPORT_SECTIONS[_section],
                subcategory="Tables",
            ),
        conda:
            "../envs/ringsim.yaml"
        log:
            f"logs/report/{_name}.log",
        benchmark:
            f"logs/report/{_name}.benchmark.tsv"
        localrule: True
        threads: res("paper", "threads")
        resources:
            mem_mb=res("paper", "mem_mb"),
            runtime=runtime("paper"),
        shell:
            "python {input.script} {input.table} --out {output.html} > {log} 2>&1"


rule overstability_snapshots:
    output:
        run=OS_SNAPSHOT_RUN,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/overstability/snapshots/omegaz{oz}_tau{tau}_lx{lx}.log",
    benchmark:
        "logs/overstability/snapshots/omegaz{oz}_tau{tau}_lx{lx}.benchmark.tsv"
    params:
        orbits=os_orbits,
        ly=OVERSTABILITY["ly"],
        relax=OVERSTABILITY["relax"],
        seed=OVERSTABILITY["seed"],
        kmax=OVERSTABILITY["kmax"],
        every=snapshot_every,
    threads: res("overstability", "threads")
    resources:
        mem_mb=res("overstability", "mem_mb"),
        runtime=runtime("overstability"),
    shell:
        "NUMBA_NUM_THREADS={threads} python -m ringsim overstability --omegaz {wildcards.oz} "
        "--tau {wildcards.tau} --lx {wildcards.lx} --ly {params.ly} --relax {params.relax} "
        "--orbits {params.orbits} --seed {params.seed} --kmax {params.kmax} --raw no "
        "--snapshots {params.every} --progress 120 --out {output.run} > {log} 2>&1"


rule waves:
    input:
        run=waves_run(),
        script=script("waves.py"),
        helpers=script("_common.py"),
    output:
        gif=f"{PRODUCTS}/waves.gif",
        html=report(
            "results/report/waves.html",
            caption="../report/waves.rst",
            category=REPORT_SECTIONS["overstability"],
            subcategory="Figures",
        ),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/waves.log",
    benchmark:
        "logs/paper/waves.benchmark.tsv"
    params:
        configfile=PROVENANCE_CONFIG,
        label=PROVENANCE_LABEL,
        quality=PROVENANCE_QUALITY,
    threads: res("paper", "threads")
    resources:
        mem_mb=res("paper", "mem_mb"),
        runtime=runtime("paper"),
    shell:
        "python {input.script} --config {params.configfile:q} --label {params.label:q} "
        "{params.quality} --out {output.gif} --out-html {output.html} {input.run} "
        "> {log} 2>&1"
