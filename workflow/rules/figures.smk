# Stage: the paper's figures (results/figures/*.{pdf,png}), each drawn from its result table.


def examples_entries(wildcards):
    """The test pools of Push-T and MetaWorld scored by the examples' backbone variant."""
    return pool_entries(VARIANT_ENVS, [backbone_model(config["examples"]["variant"])])


def examples_settings(wildcards):
    ex = config["examples"]
    return {
        "frames": ex["frames"],
        "size": ex["size"],
        "label": f"{BACKBONES[ex['variant']]} + official_l2",
        "env_settings": pool_env_settings(config),
    }


rule figure:
    input:
        P.table_csv.format(table="{figure}"),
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
