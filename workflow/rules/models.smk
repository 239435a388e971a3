# Stage: local stand-in world models, trained per env on its offline dataset: the encoder
# (masked-latent pre-training against an EMA target), then the predictor on its frozen latents.
# The official encoder swap's predictors on released frozen backbones are trained here too. Also
# which encoder and predictor files a model name stands for (local, swap or released).


include: "helpers/models.smk"


rule train_encoder:
    input:
        data=P.dataset,
    output:
        P.encoder,
    log:
        "logs/train_encoder/{env}/{variant}.log",
    benchmark:
        "benchmarks/train_encoder/{env}/{variant}.tsv"
    priority: CHAIN_PRIORITY
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["train"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["train"],  # the numerics' thread count, whatever --cores
        code=fingerprint("train_encoder.py"),
        settings=encoder_settings,
    script:
        "../scripts/train_encoder.py"


rule train_predictor:
    input:
        data=P.dataset,
        stats=P.dataset_stats,
        encoder=P.encoder,
    output:
        P.predictor,
    log:
        "logs/train_predictor/{env}/{variant}.log",
    benchmark:
        "benchmarks/train_predictor/{env}/{variant}.tsv"
    priority: CHAIN_PRIORITY
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["train"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["train"],  # the numerics' thread count, whatever --cores
        code=fingerprint("train_predictor.py"),
        settings=predictor_settings,
    script:
        "../scripts/train_predictor.py"


use rule train_predictor as train_predictor_epochs with:
    output:
        P.predictor_epochs,
    log:
        "logs/train_predictor_epochs/{env}/{variant}/ep{epochs}.log",
    benchmark:
        "benchmarks/train_predictor_epochs/{env}/{variant}/ep{epochs}.tsv"


rule heldout_losses:
    input:
        unpack(heldout_inputs),
    output:
        P.heldout_losses,
    log:
        "logs/heldout_losses/{env}/{variant}.log",
    benchmark:
        "benchmarks/heldout_losses/{env}/{variant}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=fingerprint("heldout_losses.py"),
        epochs=heldout_epochs,
        settings=heldout_settings,
    script:
        "../scripts/heldout_losses.py"


rule train_swap_predictor:
    input:
        data=P.dataset,
        stats=P.dataset_stats,
        encoder=path("checkpoint", name="{backbone}"),
    output:
        P.swap_predictor,
    log:
        "logs/train_swap_predictor/{env}/{backbone}.log",
    benchmark:
        "benchmarks/train_swap_predictor/{env}/{backbone}.tsv"
    priority: CHAIN_PRIORITY
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["train"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["train"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("train_swap_predictor.py"),
        settings=swap_settings,
        env_settings=env_settings,
    script:
        "../scripts/train_swap_predictor.py"
