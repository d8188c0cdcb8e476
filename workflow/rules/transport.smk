# Transport-coefficient experiments (docs §5.2-5.4) and Table II's extra steady runs.
#
#   results/transport/vc{vc}/{experiment}/omegaz{oz}_tau{tau}_seed{seed}.nc
#       one run of ringsim bulk | heat | tderiv: the simulation, its zone/interval data
#       and the per-run fit (zeta*, kappa*, Dp_DT/Dnu_DT/E_T with errors); resumes from
#       its .ckpt.npz
#   results/transport/vc{vc}/{experiment}_omegaz{oz}.nc
#       (omegaz, tau) dataset of the fitted coefficients, seeds combined (ringsim combine
#       --scalars-only)
#   results/transport/vc{vc}/{experiment}_fit/omegaz{oz}_tau{tau}_seed{seed}.nc
#       a run's fit recomputed from its stored data, with the fitted lines (ringsim
#       bulk-fit | heat-fit | tderiv-fit; the input of Figs. 7, 8 and 10, made for their
#       example runs)
#   results/table2/steady/vc{vc}/...   steady runs at v_c/v_B != steady.vc_ratio (Table II)
#
# ringsim bulk takes p_c(tau) from the combined steady dataset at the same v_c/v_B.


localrules:
    transport_combine,
    transport_fit,
    table2_steady_combine,


rule bulk_simulate:
    input:
        steady=steady_for_vc,
    output:
        run="results/transport/vc{vc}/bulk/omegaz{oz}_tau{tau}_seed{seed}.nc",
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/transport/bulk/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.log",
    benchmark:
        "logs/transport/bulk/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.benchmark.tsv"
    params:
        n=TRANSPORT["n"],
        relax=TRANSPORT["bulk"]["relax"],
        orbits=TRANSPORT["bulk"]["orbits"],
        amplitude=TRANSPORT["bulk"]["amplitude"],
        kick_every=TRANSPORT["bulk"]["kick_every"],
    threads: res("transport", "threads")
    resources:
        mem_mb=res("transport", "mem_mb"),
        runtime=runtime("transport", "bulk"),
    shell:
        "NUMBA_NUM_THREADS={threads} python -m ringsim bulk --omegaz {wildcards.oz} "
        "--tau {wildcards.tau} --n {params.n} --vc-ratio {wildcards.vc} "
        "--seed {wildcards.seed} --relax {params.relax} --orbits {params.orbits} "
        "--velocity-amplitude {params.amplitude} --kick-every {params.kick_every} "
        "--steady {input.steady} --progress 60 --out {output.run} > {log} 2>&1"


rule heat_simulate:
    output:
        run="results/transport/vc{vc}/heat/omegaz{oz}_tau{tau}_seed{seed}.nc",
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/transport/heat/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.log",
    benchmark:
        "logs/transport/heat/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.benchmark.tsv"
    params:
        n=TRANSPORT["n"],
        relax=TRANSPORT["heat"]["relax"],
        orbits=TRANSPORT["heat"]["orbits"],
        amplitude=TRANSPORT["heat"]["amplitude"],
        block=TRANSPORT["heat"]["block_orbits"],
    threads: res("transport", "threads")
    resources:
        mem_mb=res("transport", "mem_mb"),
        runtime=runtime("transport", "heat"),
    shell:
        "NUMBA_NUM_THREADS={threads} python -m ringsim heat --omegaz {wildcards.oz} "
        "--tau {wildcards.tau} --n {params.n} --vc-ratio {wildcards.vc} "
        "--seed {wildcards.seed} --relax {params.relax} --orbits {params.orbits} "
        "--vc-amplitude {params.amplitude} --block-orbits {params.block} "
        "--progress 60 --out {output.run} > {log} 2>&1"


rule tderiv_simulate:
    output:
        run="results/transport/vc{vc}/tderiv/omegaz{oz}_tau{tau}_seed{seed}.nc",
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/transport/tderiv/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.log",
    benchmark:
        "logs/transport/tderiv/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.benchmark.tsv"
    params:
        n=TRANSPORT["n"],
        relax=TRANSPORT["tderiv"]["relax"],
        steady=TRANSPORT["tderiv"]["steady_orbits"],
        perturbations=TRANSPORT["tderiv"]["perturbations"],
        cycle=TRANSPORT["tderiv"]["cycle_orbits"],
        factors=" ".join(str(f) for f in TRANSPORT["tderiv"]["factors"]),
        samples=TRANSPORT["tderiv"].get("samples", "relaxation"),
    threads: res("transport", "threads")
    resources:
        mem_mb=res("transport", "mem_mb"),
        runtime=runtime("transport", "tderiv"),
    shell:
        "NUMBA_NUM_THREADS={threads} python -m ringsim tderiv --omegaz {wildcards.oz} "
        "--tau {wildcards.tau} --n {params.n} --vc-ratio {wildcards.vc} "
        "--seed {wildcards.seed} --relax {params.relax} --steady-orbits {params.steady} "
        "--perturbations {params.perturbations} --cycle-orbits {params.cycle} "
        "--samples {params.samples} --factors {params.factors} --progress 60 "
        "--out {output.run} > {log} 2>&1"


# the fit of a bulk, heat or tderiv run, recomputed from the run file (cheap: no simulation)
rule transport_fit:
    input:
        run=TRANSPORT_RUN,
    output:
        fit=TRANSPORT_FIT,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/transport/{experiment}_fit/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.log",
    benchmark:
        "logs/transport/{experiment}_fit/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.benchmark.tsv"
    threads: res("measure", "threads")
    resources:
        mem_mb=res("measure", "mem_mb"),
        runtime=runtime("measure"),
    shell:
        "python -m ringsim {wildcards.experiment}-fit {input.run} --out {output.fit} > {log} 2>&1"


rule transport_combine:
    input:
        runs=transport_run_inputs,
    output:
        combined=TRANSPORT_COMBINED,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/transport/combine/vc{vc}_{experiment}_omegaz{oz}.log",
    benchmark:
        "logs/transport/combine/vc{vc}_{experiment}_omegaz{oz}.benchmark.tsv"
    params:
        label=PROVENANCE_LABEL,
    threads: res("combine", "threads")
    resources:
        mem_mb=res("combine", "mem_mb"),
        runtime=runtime("combine"),
    shell:
        "python -m ringsim combine --scalars-only --out {output.combined} "
        "--label {params.label:q} {input.runs} > {log} 2>&1"


use rule steady_simulate as table2_steady_simulate with:
    output:
        run=VC_STEADY_RUN,
    log:
        "logs/table2/steady/simulate/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.log",
    benchmark:
        "logs/table2/steady/simulate/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.benchmark.tsv"
    params:
        n=STEADY["n"],
        orbits=STEADY["orbits"],
        relax=STEADY["relax"],
        law=STEADY["law"],
        vc_ratio=lambda wildcards: wildcards.vc,
        extra=simulate_options(),


use rule steady_measure as table2_steady_measure with:
    input:
        run=VC_STEADY_RUN,
    output:
        measured=VC_STEADY_MEASURED,
    log:
        "logs/table2/steady/measure/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.log",
    benchmark:
        "logs/table2/steady/measure/vc{vc}_omegaz{oz}_tau{tau}_seed{seed}.benchmark.tsv",


use rule steady_combine as table2_steady_combine with:
    input:
        measured=vc_steady_measured_inputs,
    output:
        combined=VC_STEADY_COMBINED,
        raw=VC_STEADY_RAW,
    log:
        "logs/table2/steady/combine/vc{vc}_omegaz{oz}.log",
    benchmark:
        "logs/table2/steady/combine/vc{vc}_omegaz{oz}.benchmark.tsv",
