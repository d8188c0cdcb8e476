# Self-gravitating large-box runs (docs §6.2): simulate -> analyse -> products.
#
#   results/selfgravity/runs/rho{rho}_tau{tau}_vc{vc}_{gravity}_lx{lxl}.nc      ringsim selfgravity
#       (identical particles of internal density rho, r = r_rho / rho, the box in
#       lambda_cr; gravity full | vertical | cut; resumes from its .ckpt.npz)
#   results/selfgravity/analysis/rho{rho}_tau{tau}_vc{vc}_{gravity}_lx{lxl}.nc  ringsim onset
#   Fig. 1 (views and v_x profile at the end), Figs. 2a/b (profiles over the last orbit,
#   full and vertical-only gravity), Fig. 3 left (fig03sg: frequency against wavelength),
#   Fig. 4a (rms v_x against time), Fig. 5 (onset against tau and v_c/v_B) and
#   selfgravity_summary.csv (one row per run)


localrules:
    fig01,
    fig02ab,
    fig03sg,
    fig04a,
    fig05,
    selfgravity_summary,


rule selfgravity_simulate:
    output:
        run=SG_RUN,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/selfgravity/simulate/rho{rho}_tau{tau}_vc{vc}_{gravity}_lx{lxl}.log",
    benchmark:
        "logs/selfgravity/simulate/rho{rho}_tau{tau}_vc{vc}_{gravity}_lx{lxl}.benchmark.tsv"
    params:
        r_rho=SELFGRAVITY["r_rho"],
        ly=SELFGRAVITY["ly_lambda"],
        relax=SELFGRAVITY["relax"],
        orbits=sg_orbits,
        seed=SELFGRAVITY["seed"],
        frames=SELFGRAVITY["frames_per_orbit"],
    threads: res("selfgravity", "threads")
    resources:
        mem_mb=res("selfgravity", "mem_mb"),
        runtime=runtime("selfgravity"),
    shell:
        "NUMBA_NUM_THREADS={threads} python -m ringsim selfgravity --rho {wildcards.rho} "
        "--tau {wildcards.tau} --vc-ratio {wildcards.vc} --gravity {wildcards.gravity} "
        "--r-rho {params.r_rho} --lx-lambda {wildcards.lxl} --ly-lambda {params.ly} --relax {params.relax} "
        "--orbits {params.orbits} --seed {params.seed} --frames-per-orbit {params.frames} "
        "--threads {threads} --progress 120 --out {output.run} > {log} 2>&1"


rule selfgravity_analyse:
    input:
        run=SG_RUN,
    output:
        analysis=SG_ANALYSIS,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/selfgravity/analyse/rho{rho}_tau{tau}_vc{vc}_{gravity}_lx{lxl}.log",
    threads: res("measure", "threads")
    resources:
        mem_mb=res("measure", "mem_mb"),
        runtime=runtime("measure"),
    shell:
        "python -m ringsim onset {input.run} --out {output.analysis} > {log} 2>&1"


rule fig01:
    input:
        runs=[sg_file(SG_RUN, rho) for rho in SELFGRAVITY["fig01"]["rho"]],
        script=script("fig01.py"),
        helpers=script("_common.py"),
    output:
        pdf=f"{PRODUCTS}/fig01.pdf",
        png=report_figure(f"{PRODUCTS}/fig01.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig01.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.runs} > {log} 2>&1"


rule fig04a:
    input:
        analyses=[sg_file(SG_ANALYSIS, rho) for rho in SELFGRAVITY["fig04a"]["rho"]],
        script=script("fig04a.py"),
        helpers=script("_common.py"),
        overstability=script("_overstability.py"),
    output:
        pdf=f"{PRODUCTS}/fig04a.pdf",
        png=report_figure(f"{PRODUCTS}/fig04a.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig04a.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.analyses} > {log} 2>&1"


rule selfgravity_summary:
    input:
        analyses=sg_all_analyses(),
        runs=sg_all_runs(),
        script=script("selfgravity_summary.py"),
        helpers=script("_common.py"),
    output:
        csv=f"{PRODUCTS}/selfgravity_summary.csv",
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/selfgravity_summary.log",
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
        "{params.quality} --out {output.csv} --runs {input.runs} --analyses {input.analyses} "
        "> {log} 2>&1"


rule fig02ab:
    input:
        runs=[
            sg_file(SG_RUN, SELFGRAVITY["fig02ab"]["rho"], gravity=g)
            for g in ("full", "vertical")
        ],
        script=script("fig02ab.py"),
        helpers=script("_common.py"),
        fig02c=script("fig02c.py"),
    output:
        pdf=f"{PRODUCTS}/fig02ab.pdf",
        png=report_figure(f"{PRODUCTS}/fig02ab.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig02ab.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.runs} > {log} 2>&1"


rule fig03sg:
    input:
        analysis=sg_file(
            SG_ANALYSIS,
            SELFGRAVITY["fig03"]["rho"],
            lx_lambda=SELFGRAVITY["fig03"]["lx_lambda"],
        ),
        script=script("fig03sg.py"),
        helpers=script("_common.py"),
    output:
        pdf=f"{PRODUCTS}/fig03sg.pdf",
        png=report_figure(f"{PRODUCTS}/fig03sg.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig03sg.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.analysis} > {log} 2>&1"


rule fig05:
    input:
        analyses=fig05_analyses(),
        script=script("fig05.py"),
        helpers=script("_common.py"),
        overstability=script("_overstability.py"),
    output:
        pdf=f"{PRODUCTS}/fig05.pdf",
        png=report_figure(f"{PRODUCTS}/fig05.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig05.log",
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.analyses} > {log} 2>&1"
