# Paper products from the steady-state datasets: Table I (steady-state columns) with the
# comparison to the published values, and Figs. 6, 11, 12. Each script records the config
# file(s), run label and git commit that made the product.


localrules:
    table1,
    fig06,
    fig11,
    fig12,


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


rule fig06:
    input:
        steady=steady_combined(),
        script=script("fig06.py"),
        helpers=script("_common.py"),
        coefficients=script("_coefficients.py"),
    output:
        pdf=f"{PRODUCTS}/fig06.pdf",
        png=report_figure(f"{PRODUCTS}/fig06.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig06.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.steady} > {log} 2>&1"


rule fig11:
    input:
        steady=steady_combined(),
        script=script("fig11.py"),
        helpers=script("_common.py"),
        coefficients=script("_coefficients.py"),
    output:
        pdf=f"{PRODUCTS}/fig11.pdf",
        png=report_figure(f"{PRODUCTS}/fig11.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig11.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.steady} > {log} 2>&1"


rule fig12:
    input:
        steady=steady_combined(),
        script=script("fig12.py"),
        helpers=script("_common.py"),
        coefficients=script("_coefficients.py"),
    output:
        pdf=f"{PRODUCTS}/fig12.pdf",
        png=report_figure(f"{PRODUCTS}/fig12.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig12.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.steady} > {log} 2>&1"
