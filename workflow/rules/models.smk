# Stage: local stand-in world models, trained per env on its offline dataset: the encoder
# (masked-latent pre-training against an EMA target), then the predictor on its frozen latents.


rule train_encoder:
    input:
        data="results/datasets/{env}/data.npz",
    output:
        "results/models/{env}/{variant}/encoder.pth",
    log:
        "logs/train_encoder/{env}/{variant}.log",
    benchmark:
        "benchmarks/train_encoder/{env}/{variant}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["train"]
    params:
        code=fingerprint("train_encoder.py"),
        settings=encoder_settings,
    script:
        "../scripts/train_encoder.py"


rule train_predictor:
    input:
        data="results/datasets/{env}/data.npz",
        stats="results/datasets/{env}/stats.json",
        encoder="results/models/{env}/{variant}/encoder.pth",
    output:
        "results/models/{env}/{variant}/predictor.pth",
    log:
        "logs/train_predictor/{env}/{variant}.log",
    benchmark:
        "benchmarks/train_predictor/{env}/{variant}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["train"]
    params:
        code=fingerprint("train_predictor.py"),
        settings=predictor_settings,
    script:
        "../scripts/train_predictor.py"


use rule train_predictor as train_predictor_epochs with:
    output:
        "results/models/{env}/{variant}/predictor_ep{epochs}.pth",
    log:
        "logs/train_predictor_epochs/{env}/{variant}/ep{epochs}.log",
    benchmark:
        "benchmarks/train_predictor_epochs/{env}/{variant}/ep{epochs}.tsv"
