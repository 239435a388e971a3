# Stage: the localizability probe (Table 4). Features of every pool from the frozen model; the
# selection on train/val; one evaluation of the locked test split per selection.


def probe_model_files(wildcards):
    """The frozen world model whose latents the probe's hard baseline reads."""
    return model_files(Namespace(env=wildcards.env, model=MODEL))


def probe_score_settings(wildcards):
    return score_settings(Namespace(env=wildcards.env, model=MODEL))


def probe_split_files(splits, costs):
    """Input function: anchors, candidates and latent features (and costs) of some splits."""

    def files(wildcards):
        out = {}
        for split in splits:
            where = {"env": wildcards.env, "split": split}
            out[f"{split}_anchors"] = path("anchors", **where)
            out[f"{split}_candidates"] = path("candidates", **where)
            out[f"{split}_latent"] = path("latent_features", **where)
            if costs:
                out[f"{split}_costs"] = path("costs", **where)
        return out

    return files


def probe_settings(wildcards):
    """The probe grid and this env's hard-baseline grid."""
    return {
        "grid": config["probe"]["grid"],
        "hard": config["probe"]["hard"][wildcards.env],
    }


def selection_audit_entries(wildcards):
    return [
        {
            "env": env,
            "selection": path("selection", env=env),
            "alternatives": path("alternatives", env=env),
            "costs": path("costs", env=env, split="test"),
        }
        for env in config["probe"]["envs"]
    ]


def selection_audit_inputs(wildcards):
    keys = ("selection", "alternatives", "costs")
    return entry_files(selection_audit_entries(wildcards), keys) + [
        leakage_file("probe", env) for env in config["probe"]["envs"]
    ]


def probe_rerun_entries(wildcards):
    """Per probe domain, every split's pool files and latent features, and the locked
    evaluation's stored test score tables."""
    entries = []
    for env in config["probe"]["envs"]:
        files = probe_split_files(("train", "val", "test"), costs=True)(
            Namespace(env=env)
        )
        stored = {n: probe_scores(env, n) for n in PROBE_SCORERS}
        entries.append({"env": env, **files, **stored})
    return entries


def probe_rerun_inputs(wildcards):
    entries = probe_rerun_entries(wildcards)
    return sorted({v for e in entries for k, v in e.items() if k != "env"})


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
    params:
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
        code=fingerprint("probe_reruns.py"),
        entries=probe_rerun_entries,
        probe=config["probe"],
        seeds=config["probe"]["rerun_seeds"],
        locked_seed=config["seed"],
    script:
        "../scripts/probe_reruns.py"
