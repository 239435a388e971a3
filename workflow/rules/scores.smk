# Stage: long-format parquet score tables, one per env x split x model x scorer. One job writes
# the tables of every configured scorer of a pool: they share the model, the rendered and
# encoded observations and most of the unroll.


def score_settings(wildcards):
    """How a pool is scored; for official models also the released dims and DATA_STATS."""
    local = wildcards.model.startswith("local")
    settings = {
        "device": config["device"],
        "batch": config["scoring"]["batch"],
        "source": "trained locally in this DAG" if local else "official release",
        "official": {
            "alpha": config["scoring"]["alpha"],
            "ctxt_window": config["scoring"]["ctxt_window"],
        },
    }
    if wildcards.model == "official":
        settings["official"]["arch"] = official_arch(config["official"], wildcards.env)
        settings["official"]["data_stats"] = official_data_stats(
            config["official"], wildcards.env
        )
    return settings


def reproducibility_tables(wildcards):
    """One entry per stored official_l2 score table: the files and settings to re-score it."""
    entries = []
    for env in config["scoring"]["envs"]:
        for split in config["scoring"]["splits"]:
            w = Namespace(env=env, split=split, model=MODEL)
            entries.append(
                {
                    "env": env,
                    "scorer": "official_l2",
                    "scores": path(
                        "scores",
                        env=env,
                        split=split,
                        model=MODEL,
                        scorer="official_l2",
                    ),
                    "anchors": path("anchors", env=env, split=split),
                    "candidates": path("candidates", env=env, split=split),
                    **model_files(w),
                    "settings": score_settings(w),
                }
            )
    return entries


def reproducibility_inputs(wildcards):
    keys = ("scores", "anchors", "candidates", "encoder", "predictor")
    return entry_files(reproducibility_tables(wildcards), keys)


rule score:
    input:
        unpack(model_files),
        anchors=P.anchors,
        candidates=P.candidates,
    output:
        expand(P.scores, scorer=config["scoring"]["scorers"], allow_missing=True),
    log:
        "logs/score/{env}/{split}/{model}.log",
    benchmark:
        "benchmarks/score/{env}/{split}/{model}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    params:
        code=env_fingerprint("score.py"),
        settings=score_settings,
        env_settings=env_settings,
        scorers=config["scoring"]["scorers"],
        trace=True,  # record the files it opens, for the leakage audit
    script:
        "../scripts/score.py"


rule reproducibility:
    input:
        reproducibility_inputs,
    output:
        P.reproducibility,
    log:
        "logs/reproducibility/all.log",
    benchmark:
        "benchmarks/reproducibility/all.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    params:
        code=fingerprint("reproducibility.py"),
        tables=reproducibility_tables,
        env_settings=env_settings,
        device=config["device"],
    script:
        "../scripts/reproducibility.py"


rule diagnostic_score:
    input:
        anchors=path("anchors", env="{env}", split="test"),
        costs=path("costs", env="{env}", split="test"),
    output:
        diagnostic_scores("{env}"),
    log:
        "logs/diagnostic_score/{env}.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=env_fingerprint("diagnostic_score.py"),
        scorers=DIAGNOSTIC_SCORERS,
    script:
        "../scripts/diagnostic_score.py"
