# Stage: long-format parquet score tables, one per env x split x model x scorer. One job writes
# the tables of every configured scorer of a pool: they share the model, the rendered and
# encoded observations and most of the unroll.


rule score:
    input:
        unpack(model_files),
        anchors="results/candidates/{env}/{split}/anchors.parquet",
        candidates="results/candidates/{env}/{split}/candidates.parquet",
    output:
        expand(
            "results/scores/{{env}}/{{split}}/{{model}}/{scorer}.parquet",
            scorer=config["scoring"]["scorers"],
        ),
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
        "results/audits/reproducibility.json",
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
        anchors="results/candidates/{env}/test/anchors.parquet",
        costs="results/candidates/{env}/test/costs.parquet",
    output:
        expand(
            "results/scores/{{env}}/test/diagnostic/{scorer}.parquet",
            scorer=DIAGNOSTIC_SCORERS,
        ),
    log:
        "logs/diagnostic_score/{env}.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=env_fingerprint("diagnostic_score.py"),
        scorers=DIAGNOSTIC_SCORERS,
    script:
        "../scripts/diagnostic_score.py"
