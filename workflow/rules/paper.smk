# Table I (steady-state and transport columns) with the comparison to the published
# values. The figures of the steady datasets (Figs. 6, 11, 12) are generated with every
# other figure rule in figures.smk. Each script records the config file(s), run label and
# git commit that made the product.


localrules:
    table1,


rule table1:
    input:
        steady=table1_inputs(),
        bulk=transport_combined("bulk", omegaz_values=config["table1"]["omegaz"]),
        heat=transport_combined("heat", omegaz_values=config["table1"]["omegaz"]),
        tderiv=transport_combined("tderiv", omegaz_values=config["table1"]["omegaz"]),
        published=PUBLISHED_TABLE1,
        script=script("table1.py"),
        helpers=script("_common.py"),
    output:
        csv=f"{PRODUCTS}/table1.csv",
        md=f"{PRODUCTS}/table1.md",
        tex=f"{PRODUCTS}/table1.tex",
        cmp_csv=f"{PRODUCTS}/table1_comparison.csv",
        cmp_md=f"{PRODUCTS}/table1_comparison.md",
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/table1.log",
    benchmark:
        "logs/paper/table1.benchmark.tsv"
    params:
        zeta=ZETA_VARIANT,
        configfile=PROVENANCE_CONFIG,
        label=PROVENANCE_LABEL,
        quality=PROVENANCE_QUALITY,
        omegaz=" ".join(fmt(v) for v in config["table1"]["omegaz"]),
        tau=" ".join(fmt(v) for v in config["table1"]["tau"]),
    threads: res("paper", "threads")
    resources:
        mem_mb=res("paper", "mem_mb"),
        runtime=runtime("paper"),
    shell:
        "python {input.script} --config {params.configfile:q} --label {params.label:q} "
        "{params.quality} --published {input.published} "
        "--omegaz {params.omegaz} --tau {params.tau} "
        "--zeta-variant {params.zeta} --bulk {input.bulk} --heat {input.heat} --tderiv {input.tderiv} "
        "--out-csv {output.csv} --out-md {output.md} --out-tex {output.tex} "
        "--out-comparison-csv {output.cmp_csv} --out-comparison-md {output.cmp_md} "
        "{input.steady} > {log} 2>&1"
