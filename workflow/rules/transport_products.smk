# Paper products of the transport-coefficient experiments (docs §5): Table II and
# Figs. 7-10 (examples of each measurement, from single runs) and 13-17 (coefficients
# and derivatives vs tau and w_c, the Enskog comparison). Table I is in paper.smk.


localrules:
    fig07,
    fig08,
    fig09,
    fig10,
    fig13,
    fig14,
    fig15,
    fig16,
    fig17,
    table2,


rule fig07:
    input:
        run=example_run("bulk"),
        script=script("fig07.py"),
        helpers=script("_common.py"),
        examples=script("_examples.py"),
    output:
        pdf=f'{PRODUCTS}/fig07.pdf',
        png=report_figure(f"{PRODUCTS}/fig07.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig07.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.run} > {log} 2>&1"


rule fig08:
    input:
        run=example_run("heat"),
        script=script("fig08.py"),
        helpers=script("_common.py"),
        examples=script("_examples.py"),
    output:
        pdf=f'{PRODUCTS}/fig08.pdf',
        png=report_figure(f"{PRODUCTS}/fig08.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig08.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.run} > {log} 2>&1"


rule fig09:
    input:
        run=example_run("heat"),
        script=script("fig09.py"),
        helpers=script("_common.py"),
        examples=script("_examples.py"),
    output:
        pdf=f'{PRODUCTS}/fig09.pdf',
        png=report_figure(f"{PRODUCTS}/fig09.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig09.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.run} > {log} 2>&1"


rule fig10:
    input:
        run=example_run("tderiv"),
        script=script("fig10.py"),
        helpers=script("_common.py"),
        examples=script("_examples.py"),
    output:
        pdf=f'{PRODUCTS}/fig10.pdf',
        png=report_figure(f"{PRODUCTS}/fig10.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig10.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.run} > {log} 2>&1"


rule fig13:
    input:
        steady=steady_combined(TRANSPORT['omegaz']),
        bulk=transport_combined("bulk"),
        heat=transport_combined("heat"),
        script=script("fig13.py"),
        helpers=script("_common.py"),
    output:
        pdf=f'{PRODUCTS}/fig13.pdf',
        png=report_figure(f"{PRODUCTS}/fig13.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig13.log",
    params:
        zeta=ZETA_VARIANT,
        configfile=PROVENANCE_CONFIG,
        label=PROVENANCE_LABEL,
        quality=PROVENANCE_QUALITY,
    threads: res("paper", "threads")
    resources:
        mem_mb=res("paper", "mem_mb"),
        runtime=runtime("paper"),
    shell:
        "python {input.script} --config {params.configfile:q} --label {params.label:q} "
        "{params.quality} --out {output.pdf} --out {output.png} {input.steady} "
        "--zeta-variant {params.zeta} --bulk {input.bulk} --heat {input.heat} > {log} 2>&1"


rule fig14:
    input:
        steady=steady_combined(TRANSPORT['omegaz']),
        bulk=transport_combined("bulk"),
        heat=transport_combined("heat"),
        script=script("fig14.py"),
        helpers=script("_common.py"),
    output:
        pdf=f'{PRODUCTS}/fig14.pdf',
        png=report_figure(f"{PRODUCTS}/fig14.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig14.log",
    params:
        zeta=ZETA_VARIANT,
        configfile=PROVENANCE_CONFIG,
        label=PROVENANCE_LABEL,
        quality=PROVENANCE_QUALITY,
    threads: res("paper", "threads")
    resources:
        mem_mb=res("paper", "mem_mb"),
        runtime=runtime("paper"),
    shell:
        "python {input.script} --config {params.configfile:q} --label {params.label:q} "
        "{params.quality} --out {output.pdf} --out {output.png} {input.steady} "
        "--zeta-variant {params.zeta} --bulk {input.bulk} --heat {input.heat} > {log} 2>&1"


rule fig15:
    input:
        steady=steady_combined(TRANSPORT['omegaz']),
        published=PUBLISHED_TABLE1,
        script=script("fig15.py"),
        helpers=script("_common.py"),
    output:
        pdf=f'{PRODUCTS}/fig15.pdf',
        png=report_figure(f"{PRODUCTS}/fig15.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig15.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} "
        "--published {input.published} {input.steady} > {log} 2>&1"


rule fig16:
    input:
        steady=steady_combined(TRANSPORT['omegaz']),
        tderiv=transport_combined("tderiv"),
        published=PUBLISHED_TABLE1,
        script=script("fig16.py"),
        helpers=script("_common.py"),
    output:
        pdf=f'{PRODUCTS}/fig16.pdf',
        png=report_figure(f"{PRODUCTS}/fig16.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig16.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.steady} "
        "--published {input.published} --tderiv {input.tderiv} > {log} 2>&1"


rule fig17:
    input:
        steady=steady_combined(TRANSPORT['omegaz']),
        bulk=transport_combined("bulk"),
        heat=transport_combined("heat"),
        script=script("fig17.py"),
        helpers=script("_common.py"),
    output:
        pdf=f'{PRODUCTS}/fig17.pdf',
        png=report_figure(f"{PRODUCTS}/fig17.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig17.log",
    params:
        zeta=ZETA_VARIANT,
        configfile=PROVENANCE_CONFIG,
        label=PROVENANCE_LABEL,
        quality=PROVENANCE_QUALITY,
    threads: res("paper", "threads")
    resources:
        mem_mb=res("paper", "mem_mb"),
        runtime=runtime("paper"),
    shell:
        "python {input.script} --config {params.configfile:q} --label {params.label:q} "
        "{params.quality} --out {output.pdf} --out {output.png} {input.steady} "
        "--zeta-variant {params.zeta} --bulk {input.bulk} --heat {input.heat} > {log} 2>&1"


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
