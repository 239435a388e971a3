# Stage: the end-to-end JEPA in LeWorldModel's recipe (model `lewm`, arcbench.models.lewm), per
# env: its own dataset (a random stream of its own), training from pixels, and its k=1
# development episodes beside the simulator oracle (model selection only, never a paper table).


include: "helpers/lewm.smk"


rule lewm_dataset:
    output:
        data=P.lewm_dataset,
        stats=P.lewm_dataset_stats,
    log:
        "logs/lewm_dataset/{env}.log",
    benchmark:
        "benchmarks/lewm_dataset/{env}.tsv"
    priority: CHAIN_PRIORITY
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["datasets"]
    params:
        threads=config["threads"]["datasets"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("dataset.py"),
        spec=lewm_dataset_spec,
        seed=config["seed"],
        env_settings=env_settings,
    script:
        "../scripts/dataset.py"


rule train_lewm:
    input:
        data=P.lewm_dataset,
        stats=P.lewm_dataset_stats,
    output:
        encoder=P.lewm_encoder,
        predictor=P.lewm_predictor,
        report=P.lewm_training,
    log:
        "logs/train_lewm/{env}.log",
    benchmark:
        "benchmarks/train_lewm/{env}.tsv"
    priority: CHAIN_PRIORITY
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["train"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["train"],  # the numerics' thread count, whatever --cores
        code=fingerprint("train_lewm.py"),
        settings=lewm_settings,
    script:
        "../scripts/train_lewm.py"


# The proprio-only control (arcbench.models.proprio_only): lewm's dataset, settings and budget
# (lewm_settings, unchanged), its frames never read.
rule train_proprio_only:
    input:
        data=P.lewm_dataset,
        stats=P.lewm_dataset_stats,
    output:
        predictor=P.proprio_predictor,
        report=P.proprio_training,
    log:
        "logs/train_proprio_only/{env}.log",
    benchmark:
        "benchmarks/train_proprio_only/{env}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["train"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["train"],  # the numerics' thread count, whatever --cores
        code=fingerprint("train_proprio_only.py"),
        settings=lewm_settings,
        image_size=config["envs"]["image_size"],
    script:
        "../scripts/train_proprio_only.py"


rule lewm_development:
    input:
        unpack(model_files),
    output:
        P.lewm_dev,
    log:
        "logs/lewm_development/{env}/{model}.log",
    benchmark:
        "benchmarks/lewm_development/{env}/{model}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("development_episodes.py"),
        study=development_spec,
        pool_seeds=pool_seeds,
        other_seeds=closed_loop_seeds,
        oracle=plans_oracle,
        settings=score_settings,
        env_settings=env_settings,
        seed=config["seed"],
    script:
        "../scripts/development_episodes.py"


use rule lewm_development as lewm_development_objective with:
    output:
        P.lewm_dev_objective,
    log:
        "logs/lewm_development/{env}/{model}/{objective}.log",
    benchmark:
        "benchmarks/lewm_development/{env}/{model}/{objective}.tsv"


rule lewm_development_table:
    input:
        lambda wildcards: [e["diagnosis"] for e in development_entries(wildcards)],
    output:
        **table_files("lewm_development"),
    log:
        "logs/lewm_development_table/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("planning_diagnosis_table.py"),
        entries=development_entries,
        settings=audit_settings,
    script:
        "../scripts/planning_diagnosis_table.py"


# Table 2's columns for the end-to-end JEPA on every scored env (beyond the paper: does the
# Mirage persist in a model that plans?), by the same script as Table 2.
use rule official_audits as lewm_audits with:
    input:
        audited(lewm_audits_entries),
    output:
        **table_files("lewm_audits"),
    log:
        "logs/lewm_audits/all.log",
    params:
        code=fingerprint("official_audits.py"),
        entries=lewm_audits_entries,
        settings=audit_settings,
