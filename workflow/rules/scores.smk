# Stage: long-format parquet score tables, one per env x split x model x scorer.


rule score:
    input:
        unpack(model_files),
        anchors="results/candidates/{env}/{split}/anchors.parquet",
        candidates="results/candidates/{env}/{split}/candidates.parquet",
    output:
        "results/scores/{env}/{split}/{model}/{scorer}.parquet",
    log:
        "logs/score/{env}/{split}/{model}/{scorer}.log",
    benchmark:
        "benchmarks/score/{env}/{split}/{model}/{scorer}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    params:
        code=env_fingerprint("score.py"),
        settings=score_settings,
        env_settings=env_settings,
    script:
        "../scripts/score.py"
