# Paper products of the transport-coefficient experiments (docs §5): Table II and
# Figs. 7-10 (examples of each measurement, from single runs) and 13-17 (coefficients
# and derivatives vs tau and w_c, the Enskog comparison). Table I is in paper.smk.


localrules:
    table2,


rule table2:
    input:
        data=table2_inputs(),
        published=PUBLISHED_TABLE2,
        script=script("table2.py"),
        helpers=script("_common.py"),
        table1_script=script("table1.py"),
    output:
        csv=f'{PRODUCTS}/table2.csv',
        md=f'{PRODUCTS}/table2.md',
        tex=f'{PRODUCTS}/table2.tex',
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/table2.log",
    benchmark:
        "logs/paper/table2.benchmark.tsv"
    params:
        zeta=ZETA_VARIANT,
        configfile=PROVENANCE_CONFIG,
        label=PROVENANCE_LABEL,
        quality=PROVENANCE_QUALITY,
        tau=TABLE2_TAU,
    threads: res("paper", "threads")
    resources:
        mem_mb=res("paper", "mem_mb"),
        runtime=runtime("paper"),
    shell:
        "python {input.script} --config {params.configfile:q} --label {params.label:q} "
        "{params.quality} --published {input.published} --tau {params.tau} --zeta-variant {params.zeta} "
        "--out-csv {output.csv} --out-md {output.md} --out-tex {output.tex} {input.data} "
        "> {log} 2>&1"
