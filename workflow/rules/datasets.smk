# Stage: offline datasets (trajectories with images, states, proprio, actions) and their
# normalisation statistics, collected in the real simulators.


include: "helpers/datasets.smk"


rule dataset:
    output:
        data=P.dataset,
        stats=P.dataset_stats,
    log:
        "logs/dataset/{env}.log",
    benchmark:
        "benchmarks/dataset/{env}.tsv"
    priority: CHAIN_PRIORITY
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["datasets"]
    params:
        threads=config["threads"]["datasets"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("dataset.py"),
        spec=dataset_spec,
        seed=config["seed"],
        env_settings=env_settings,
    script:
        "../scripts/dataset.py"


use rule dataset as dev_dataset with:
    output:
        data=P.dev_dataset,
        stats=P.dev_dataset_stats,
    log:
        "logs/dev_dataset/{env}.log",
    benchmark:
        "benchmarks/dev_dataset/{env}.tsv"
    priority: 0
    params:
        threads=config["threads"]["datasets"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("dataset.py"),
        spec=dev_dataset_spec,
        seed=config["seed"],
        env_settings=env_settings,
