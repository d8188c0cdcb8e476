# Large-box overstability runs (docs §6.1): simulate -> analyse.
#
#   results/overstability/runs/omegaz{oz}_tau{tau}_lx{lx}.nc      ringsim overstability
#       (L_x = lx, L_y = overstability.ly, N = round(tau L_x L_y / pi); the orbits come
#       from the survey or figure entry of the config that asks for the run; resumes from
#       its .ckpt.npz)
#   results/overstability/analysis/omegaz{oz}_tau{tau}_lx{lx}.nc  ringsim onset
#       (growth rates per k, Lomb frequencies, rms v_x per orbit, onset decision)


rule overstability_simulate:
    output:
        run=OS_RUN,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/overstability/simulate/omegaz{oz}_tau{tau}_lx{lx}.log",
    benchmark:
        "logs/overstability/simulate/omegaz{oz}_tau{tau}_lx{lx}.benchmark.tsv"
    params:
        orbits=os_orbits,
        ly=OVERSTABILITY["ly"],
        relax=OVERSTABILITY["relax"],
        seed=OVERSTABILITY["seed"],
        kmax=OVERSTABILITY["kmax"],
    threads: res("overstability", "threads")
    resources:
        mem_mb=res("overstability", "mem_mb"),
        runtime=runtime("overstability"),
    shell:
        "NUMBA_NUM_THREADS={threads} python -m ringsim overstability --omegaz {wildcards.oz} "
        "--tau {wildcards.tau} --lx {wildcards.lx} --ly {params.ly} --relax {params.relax} "
        "--orbits {params.orbits} --seed {params.seed} --kmax {params.kmax} --raw no "
        "--progress 120 "
        "--out {output.run} > {log} 2>&1"


rule overstability_analyse:
    input:
        run=OS_RUN,
    output:
        analysis=OS_ANALYSIS,
    conda:
        "../envs/ringsim.yaml"
    log:
        "logs/overstability/analyse/omegaz{oz}_tau{tau}_lx{lx}.log",
    benchmark:
        "logs/overstability/analyse/omegaz{oz}_tau{tau}_lx{lx}.benchmark.tsv"
    threads: res("measure", "threads")
    resources:
        mem_mb=res("measure", "mem_mb"),
        runtime=runtime("measure"),
    shell:
        "python -m ringsim onset {input.run} --out {output.analysis} > {log} 2>&1"
