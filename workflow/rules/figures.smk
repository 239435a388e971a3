# Stage: the paper's figures (results/figures/*.{pdf,png}), each drawn from its result table.


rule figure:
    input:
        "results/tables/{figure}.csv",
    output:
        pdf="results/figures/{figure}.pdf",
        png="results/figures/{figure}.png",
    log:
        "logs/figure/{figure}.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("figure.py"),
    script:
        "../scripts/figure.py"


rule figure_examples:
    input:
        examples_inputs,
    output:
        pdf="results/figures/vjepa_mirage_examples.pdf",
        png="results/figures/vjepa_mirage_examples.png",
    log:
        "logs/figure_examples/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        # the script's imports plus the simulators it replays candidates in
        code=fingerprint(
            "figure_examples.py", *(ENV_MODULES[env] for env in VARIANT_ENVS)
        ),
        entries=examples_entries,
        settings=examples_settings,
    script:
        "../scripts/figure_examples.py"
