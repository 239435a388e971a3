# Stage: long-format parquet score tables, one per env x split x model x scorer. One job writes
# the tables of every configured scorer of a pool: they share the model, the rendered and
# encoded observations and most of the unroll.


include: "helpers/scores.smk"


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
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=score_code,
        settings=score_settings,
        env_settings=env_settings,
        scorers=config["scoring"]["scorers"],
        trace=True,  # record the files it opens, for the leakage audit
        plugin_code=plugin_code,  # a plug-in's source folders count as code in the trace
    script:
        "../scripts/score.py"


# A plug-in that scores candidates itself (kind `scorer`): the same job, one `plugin` table.
use rule score as score_plugin with:
    output:
        path("scores", env="{env}", split="{split}", model="{model}", scorer="plugin"),
    log:
        "logs/score_plugin/{env}/{split}/{model}.log",
    benchmark:
        "benchmarks/score_plugin/{env}/{split}/{model}.tsv"
    params:
        threads=config["threads"]["score"],
        code=score_code,
        settings=score_settings,
        env_settings=env_settings,
        scorers=["plugin"],
        trace=True,
        plugin_code=plugin_code,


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
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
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
