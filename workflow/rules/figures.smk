# Every figure rule of the steady, transport and overstability experiments, generated
# from one mapping: figure -> its inputs, the helper scripts it imports and the arguments
# that follow `--out PDF --out PNG`. Each rule runs workflow/scripts/{figure}.py with the
# provenance options (config, label, quality), writes the PDF and PNG that PAPER_PRODUCTS
# (common.smk) names (the PNG marked for the report) and logs to logs/paper/{figure}.log.
# The tables (Table I, Table II, the coefficient table, beta_cr) have rules of their own
# (paper.smk, transport_products.smk, overstability_products.smk); the self-gravity
# figures are in selfgravity.smk.

#: the steady datasets of the transport grid's Omega_z/Omega, and the transport datasets
_TRANSPORT_STEADY = steady_combined(TRANSPORT["omegaz"])
_ZETA_ARGS = f"{{input.steady}} --zeta-variant {ZETA_VARIANT} --bulk {{input.bulk}} --heat {{input.heat}}"

def format_arguments(template, input):
    """``template`` with its ``{input.NAME}`` fields filled as Snakemake's shell would."""
    from snakemake.utils import format as snakemake_format

    return snakemake_format(template, input=input)


#: figure -> (inputs, helper scripts besides _common.py, arguments after the outputs)
FIGURES = {
    # steady state (docs §5.1), beside the published Table I
    **{
        name: ({"steady": steady_combined()}, ["_coefficients.py"], "{input.steady}")
        for name in ("fig06", "fig11", "fig12")
    },
    # single-run examples of each measurement (docs §5.2-5.4)
    "fig07": ({"fit": example_run("bulk", TRANSPORT_FIT)}, ["_examples.py"], "{input.fit}"),
    "fig08": ({"fit": example_run("heat", TRANSPORT_FIT)}, ["_examples.py"], "{input.fit}"),
    "fig09": ({"run": example_run("heat")}, ["_examples.py"], "{input.run}"),
    "fig10": ({"fit": example_run("tderiv", TRANSPORT_FIT)}, ["_examples.py"], "{input.fit}"),
    # the coefficients against tau and w_c, and the kinetic theories
    **{
        name: (
            {
                "steady": _TRANSPORT_STEADY,
                "bulk": transport_combined("bulk"),
                "heat": transport_combined("heat"),
            },
            ["_coefficients.py"],
            _ZETA_ARGS,
        )
        for name in ("fig13", "fig14", "fig17")
    },
    "fig15": (
        {"steady": _TRANSPORT_STEADY, "published": PUBLISHED_TABLE1},
        ["_coefficients.py"],
        "--published {input.published} {input.steady}",
    ),
    "fig16": (
        {
            "steady": _TRANSPORT_STEADY,
            "tderiv": transport_combined("tderiv"),
            "published": PUBLISHED_TABLE1,
        },
        ["_coefficients.py"],
        "{input.steady} --published {input.published} --tderiv {input.tderiv}",
    ),
    # large boxes (docs §6.1)
    "fig02c": ({"run": os_run(**OVERSTABILITY["fig02c"])}, ["_overstability.py"], "{input.run}"),
    "fig03": (
        {
            "analysis": os_analysis(**OVERSTABILITY["fig03"]),
            "coefficients": COEFFICIENTS,
            "published": PUBLISHED_TABLE1,
        },
        ["_overstability.py"],
        "--coefficients {input.coefficients} --published {input.published} {input.analysis}",
    ),
    "fig04b": (
        {
            "analyses": fig04b_analyses(),
            "selfgravity": sg_main(SG_ANALYSIS, SELFGRAVITY["fig04b"]["rho"], gravity="vertical"),
        },
        ["_overstability.py"],
        "--selfgravity {input.selfgravity} {input.analyses}",
    ),
    "onset": ({"analyses": survey_analyses()}, ["_overstability.py"], "{input.analyses}"),
}


for _figure, (_inputs, _helpers, _args) in FIGURES.items():

    rule:
        name:
            _figure
        input:
            **_inputs,
            script=script(f"{_figure}.py"),
            helpers=[script(h) for h in ("_common.py", *_helpers)],
        output:
            pdf=PAPER_PRODUCTS[_figure][0],
            png=report_figure(PAPER_PRODUCTS[_figure][1]),
        conda:
            "../envs/ringsim.yaml"
        log:
            f"logs/paper/{_figure}.log",
        benchmark:
            f"logs/paper/{_figure}.benchmark.tsv"
        localrule: True
        params:
            configfile=PROVENANCE_CONFIG,
            label=PROVENANCE_LABEL,
            quality=PROVENANCE_QUALITY,
            # the figure's own arguments, formatted per job (a shell command must not
            # refer to the loop variables: Snakemake evaluates it when the job runs)
            args=lambda wildcards, input, _template=_args: format_arguments(_template, input),
        threads: res("paper", "threads")
        resources:
            mem_mb=res("paper", "mem_mb"),
            runtime=runtime("paper"),
        shell:
            "python {input.script} --config {params.configfile:q} --label {params.label:q} "
            "{params.quality} --out {output.pdf} --out {output.png} {params.args} > {log} 2>&1"
