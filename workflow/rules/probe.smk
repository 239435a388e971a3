# Stage: the localizability probe (Table 4). Features of every pool from the frozen model; the
# selection on train/val; one evaluation of the locked test split per selection.


include: "helpers/probe.smk"


rule probe_features:
    input:
        unpack(probe_model_files),
        anchors=P.anchors,
        candidates=P.candidates,
    output:
        P.latent_features,
    log:
        "logs/probe_features/{env}/{split}.log",
    benchmark:
        "benchmarks/probe_features/{env}/{split}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("probe_features.py"),
        settings=probe_score_settings,
        env_settings=env_settings,
        trace=True,  # record the files it opens, for the leakage audit
    script:
        "../scripts/probe_features.py"


rule probe_select:
    input:
        unpack(probe_split_files(("train", "val"), costs=True)),
    output:
        P.selection,
    log:
        "logs/probe_select/{env}.log",
    benchmark:
        "benchmarks/probe_select/{env}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=fingerprint("probe_select.py"),
        probe=probe_settings,
        seed=config["seed"],
        trace=True,
    script:
        "../scripts/probe_select.py"


rule probe_evaluate:
    input:
        unpack(probe_split_files(("train",), costs=True)),
        unpack(probe_split_files(("test",), costs=False)),
        selection=P.selection,
    output:
        **{name: probe_scores("{env}", name) for name in PROBE_SCORERS},
        alternatives=P.alternatives,
        terminals=P.terminals,
    log:
        "logs/probe_evaluate/{env}.log",
    benchmark:
        "benchmarks/probe_evaluate/{env}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=fingerprint("probe_evaluate.py"),
        probe=probe_settings,
        trace=True,
    script:
        "../scripts/probe_evaluate.py"


rule selection_audit:
    input:
        selection_audit_inputs,
    output:
        P.selection_audit,
    log:
        "logs/selection_audit/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("selection_audit.py"),
        entries=selection_audit_entries,
    script:
        "../scripts/selection_audit.py"


rule probe_reruns:
    input:
        probe_rerun_inputs,
    output:
        P.reruns,
    log:
        "logs/probe_reruns/all.log",
    benchmark:
        "benchmarks/probe_reruns/all.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=fingerprint("probe_reruns.py"),
        entries=probe_rerun_entries,
        probe=config["probe"],
        seeds=config["probe"]["rerun_seeds"],
        locked_seed=config["seed"],
    script:
        "../scripts/probe_reruns.py"
