# Products of the overstability experiment (docs §6.1) and the beta_cr comparison (docs §7):
# Figs. 2c, 3, 4b, the onset-survey figure, the project's own coefficient table (input of
# the linear stability analysis) and the beta_cr table and figure (the last rule).


localrules:
    coefficients,
    betacr,


rule coefficients:
    input:
        steady=steady_combined(TRANSPORT["omegaz"]),
        bulk=transport_combined("bulk"),
        heat=transport_combined("heat"),
        tderiv=transport_combined("tderiv"),
        script=script("coefficients.py"),
        helpers=script("_common.py"),
    output:
        csv=COEFFICIENTS,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/coefficients.log",
    benchmark:
        "logs/paper/coefficients.benchmark.tsv"
    params:
        configfile=PROVENANCE_CONFIG,
        label=PROVENANCE_LABEL,
        quality=PROVENANCE_QUALITY,
        zeta=ZETA_VARIANT,
    threads: res("paper", "threads")
    resources:
        mem_mb=res("paper", "mem_mb"),
        runtime=runtime("paper"),
    shell:
        "python {input.script} --config {params.configfile:q} --label {params.label:q} "
        "{params.quality} --zeta-variant {params.zeta} --out {output.csv} {input.steady} "
        "--bulk {input.bulk} --heat {input.heat} --tderiv {input.tderiv} > {log} 2>&1"


rule betacr:
    input:
        analyses=survey_analyses(),
        coefficients=COEFFICIENTS,
        published=PUBLISHED_TABLE1,
        steady=steady_combined(),
        selfgravity=[
            sg_path(SG_ANALYSIS, key) for key in fig05_keys() if key[3] == "mono"
        ],
        script=script("betacr.py"),
        helpers=script("_common.py"),
        overstability=script("_overstability.py"),
    output:
        csv=f"{PRODUCTS}/betacr.csv",
        md=f"{PRODUCTS}/betacr.md",
        tex=f"{PRODUCTS}/betacr.tex",
        pdf=f"{PRODUCTS}/betacr.pdf",
        png=report_figure(f"{PRODUCTS}/betacr.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/betacr.log",
    benchmark:
        "logs/paper/betacr.benchmark.tsv"
    params:
        configfile=PROVENANCE_CONFIG,
        label=PROVENANCE_LABEL,
        quality=PROVENANCE_QUALITY,
        band_samples=BETACR_BAND["samples"],
        band_seed=BETACR_BAND["seed"],
    threads: res("paper", "threads")
    resources:
        mem_mb=res("paper", "mem_mb"),
        runtime=runtime("paper"),
    shell:
        "python {input.script} --config {params.configfile:q} --label {params.label:q} "
        "{params.quality} --band-samples {params.band_samples} --band-seed {params.band_seed} "
        "--coefficients {input.coefficients} --published {input.published} "
        "--out-csv {output.csv} --out-md {output.md} --out-tex {output.tex} "
        "--out {output.pdf} --out {output.png} {input.analyses} --steady {input.steady} "
        "--selfgravity {input.selfgravity} > {log} 2>&1"
