# Stage: the paper's figures (results/figures/*.{pdf,png}), each drawn from its result table.


include: "helpers/figures.smk"


rule figure:
    input:
        lambda wildcards: path("table_csv", table=layout.table_of(wildcards.figure)),
    output:
        pdf=P.figure_pdf,
        png=P.figure_png,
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
        audited(examples_entries),
    output:
        pdf=path("figure_pdf", figure="vjepa_mirage_examples"),
        png=path("figure_png", figure="vjepa_mirage_examples"),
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
