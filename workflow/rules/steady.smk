# Steady-state experiment (docs §5.1): simulate -> measure -> combine.
#
#   results/steady/runs/omegaz{oz}_tau{tau}_seed{seed}.nc      raw run (ringsim steady;
#                                                              simulated relax + orbits;
#                                                              resumes from .ckpt.npz)
#   results/steady/measured/omegaz{oz}_tau{tau}_seed{seed}.nc  scalars (ringsim measure)
#   results/steady/steady_omegaz{oz}.nc                        (omegaz, tau), seeds combined
#   results/steady/raw/steady_omegaz{oz}_seeds.nc              (omegaz, tau, seed)


localrules:
    steady_combine,


rule steady_simulate:
    output:
        run=STEADY_RUN,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/steady/simulate/omegaz{oz}_tau{tau}_seed{seed}.log",
    benchmark:
        "logs/steady/simulate/omegaz{oz}_tau{tau}_seed{seed}.benchmark.tsv"
    params:
        n=STEADY["n"],
        orbits=STEADY["orbits"],
        relax=STEADY["relax"],
        law=STEADY["law"],
        vc_ratio=STEADY["vc_ratio"],
        extra=simulate_options(),
    threads: res("simulate", "threads")
    resources:
        mem_mb=res("simulate", "mem_mb"),
        runtime=runtime("simulate"),
    shell:
        "NUMBA_NUM_THREADS={threads} OMP_NUM_THREADS={threads} "
        "python -m ringsim steady --omegaz {wildcards.oz} --tau {wildcards.tau} "
        "--n {params.n} --orbits {params.orbits} --relax {params.relax} "
        "--seed {wildcards.seed} --law {params.law} --vc-ratio {params.vc_ratio} "
        "{params.extra} --progress 60 --out {output.run} > {log} 2>&1"


rule steady_measure:
    input:
        run=STEADY_RUN,
    output:
        measured=STEADY_MEASURED,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/steady/measure/omegaz{oz}_tau{tau}_seed{seed}.log",
    benchmark:
        "logs/steady/measure/omegaz{oz}_tau{tau}_seed{seed}.benchmark.tsv"
    params:
        relax=STEADY["relax"],
        block=block_option(),
    threads: res("measure", "threads")
    resources:
        mem_mb=res("measure", "mem_mb"),
        runtime=runtime("measure"),
    shell:
        "python -m ringsim measure {input.run} --out {output.measured} "
        "--relax {params.relax} {params.block} > {log} 2>&1"


rule steady_combine:
    input:
        measured=steady_measured_inputs,
    output:
        combined=STEADY_COMBINED,
        raw=STEADY_RAW,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/steady/combine/omegaz{oz}.log",
    benchmark:
        "logs/steady/combine/omegaz{oz}.benchmark.tsv"
    params:
        label=PROVENANCE_LABEL,
    threads: res("combine", "threads")
    resources:
        mem_mb=res("combine", "mem_mb"),
        runtime=runtime("combine"),
    shell:
        "python -m ringsim combine --out {output.combined} --raw-out {output.raw} "
        "--label {params.label:q} {input.measured} > {log} 2>&1"
