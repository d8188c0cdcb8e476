# Self-gravitating large-box runs (docs §6.2): simulate -> analyse -> products.
#
#   results/selfgravity/runs/rho{rho}_tau{tau}_{law}_{sizes}_{gravity}_lx{lxl}_ly{lyl}.nc
#       ringsim selfgravity: internal density rho; law vc{v_c/v_B} (Bridges, physical
#       v_B = 0.077 mm/s) or eps{eps_n} (constant); sizes mono (identical, r = r_rho /
#       rho) or powerlaw (selfgravity.sizes); gravity full | vertical | cut; the box in
#       lambda_cr, radial (lxl) and azimuthal (lyl); resumes from its .ckpt.npz
#   results/selfgravity/analysis/<the same name>.nc                          ringsim onset
#   Fig. 1 (views and v_x profile at the end), Figs. 2a/b (profiles over the last orbit,
#   full and vertical-only gravity), Fig. 3 left (fig03sg: frequency against wavelength),
#   Fig. 4a (rms v_x against time, with the gravity-cut runs), Fig. 5 (onset against tau
#   and v_c/v_B, and the size-distribution runs per size bin) and selfgravity_summary.csv
#   (one row per run, with the wake analysis of the final state); wake_history.csv/.pdf
#   (the wakes' pitch and wavelength at every snapshot of the wake_history runs, which
#   take --snapshots)


localrules:
    fig01,
    fig02ab,
    fig03sg,
    fig04a,
    fig05,
    selfgravity_summary,
    wake_history,


rule selfgravity_simulate:
    output:
        run=SG_RUN,
    conda:
        "../envs/ringsim.yaml"
    log:
        f"logs/selfgravity/simulate/{SG_NAME}.log",
    benchmark:
        f"logs/selfgravity/simulate/{SG_NAME}.benchmark.tsv"
    params:
        r_rho=SELFGRAVITY["r_rho"],
        relax=SELFGRAVITY["relax"],
        orbits=sg_orbits,
        seed=SELFGRAVITY["seed"],
        frames=SELFGRAVITY["frames_per_orbit"],
        law=sg_law_options,
        snapshots=sg_snapshot_option,
    threads: res("selfgravity", "threads")
    resources:
        mem_mb=res("selfgravity", "mem_mb"),
        runtime=runtime("selfgravity"),
    shell:
        "NUMBA_NUM_THREADS={threads} python -m ringsim selfgravity --rho {wildcards.rho} "
        "--tau {wildcards.tau} {params.law} --gravity {wildcards.gravity} "
        "--r-rho {params.r_rho} --lx-lambda {wildcards.lxl} --ly-lambda {wildcards.lyl} --relax {params.relax} "
        "--orbits {params.orbits} --seed {params.seed} --frames-per-orbit {params.frames} "
        "--threads {threads} {params.snapshots} --progress 120 --out {output.run} > {log} 2>&1"


rule selfgravity_analyse:
    input:
        run=SG_RUN,
    output:
        analysis=SG_ANALYSIS,
    conda:
        "../envs/ringsim.yaml"
    log:
        f"logs/selfgravity/analyse/{SG_NAME}.log",
    benchmark:
        f"logs/selfgravity/analyse/{SG_NAME}.benchmark.tsv"
    threads: res("measure", "threads")
    resources:
        mem_mb=res("measure", "mem_mb"),
        runtime=runtime("measure"),
    shell:
        "python -m ringsim onset {input.run} --out {output.analysis} > {log} 2>&1"


rule fig01:
    input:
        runs=[sg_main(SG_RUN, rho) for rho in SELFGRAVITY["fig01"]["rho"]],
        script=script("fig01.py"),
        helpers=script("_common.py"),
    output:
        pdf=f"{PRODUCTS}/fig01.pdf",
        png=report_figure(f"{PRODUCTS}/fig01.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig01.log",
    benchmark:
        "logs/paper/fig01.benchmark.tsv"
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
        analyses=[sg_main(SG_ANALYSIS, rho) for rho in SELFGRAVITY["fig04a"]["rho"]]
        + [sg_file(SG_ANALYSIS, run) for run in cut_runs(config)],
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
    benchmark:
        "logs/paper/fig04a.benchmark.tsv"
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
    benchmark:
        "logs/paper/selfgravity_summary.benchmark.tsv"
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


rule wake_history:
    input:
        runs=wake_history_inputs(),
        script=script("wake_history.py"),
        helpers=script("_common.py"),
    output:
        csv=PAPER_PRODUCTS["wake_history"][0],
        pdf=PAPER_PRODUCTS["wake_history"][1],
        png=report_figure(PAPER_PRODUCTS["wake_history"][2]),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/wake_history.log",
    benchmark:
        "logs/paper/wake_history.benchmark.tsv"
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
        "{params.quality} --csv {output.csv} --out {output.pdf} --out {output.png} "
        "{input.runs} > {log} 2>&1"


rule fig02ab:
    input:
        runs=[
            sg_main(SG_RUN, SELFGRAVITY["fig02ab"]["rho"], gravity=g)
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
    benchmark:
        "logs/paper/fig02ab.benchmark.tsv"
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
        analysis=sg_file(SG_ANALYSIS, fig03_run(config)),
        script=script("fig03sg.py"),
        helpers=script("_common.py"),
    output:
        pdf=f"{PRODUCTS}/fig03sg.pdf",
        png=report_figure(f"{PRODUCTS}/fig03sg.png"),
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/paper/fig03sg.log",
    benchmark:
        "logs/paper/fig03sg.benchmark.tsv"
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
        runs=fig05_runs(),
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
    benchmark:
        "logs/paper/fig05.benchmark.tsv"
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
        "{params.quality} --out {output.pdf} --out {output.png} {input.analyses} "
        "--runs {input.runs} > {log} 2>&1"
