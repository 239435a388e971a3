# Stage: the encoder-swap cadence audit - the closed loop with each local backbone of the
# encoder swap, k=1 vs k=6 with seed-level intervals (Table 7, Figure 6).


include: "helpers/cadence.smk"


rule cadence_episodes:
    input:
        unpack(model_files),
    output:
        episodes=P.cadence_episodes_seed,
        trajectories=P.cadence_trajectories_seed,
    log:
        "logs/cadence_episodes/{env}/{model}/seed{seed}.log",
    benchmark:
        "benchmarks/cadence_episodes/{env}/{model}/seed{seed}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("closed_loop_episodes.py"),
        study=cadence_spec,
        pool_seeds=pool_seeds,
        settings=score_settings,
        env_settings=env_settings,
        seed=config["seed"],
        trace=True,  # record the files it opens, for the leakage audit
    script:
        "../scripts/closed_loop_episodes.py"


use rule masking_merge as cadence_merge with:
    input:
        episodes=lambda wildcards: seed_files(
            "cadence_episodes_seed", wildcards, CADENCE
        ),
        trajectories=lambda wildcards: seed_files(
            "cadence_trajectories_seed", wildcards, CADENCE
        ),
    output:
        episodes=P.cadence_episodes,
        trajectories=P.cadence_trajectories,
    log:
        "logs/cadence_merge/{env}/{model}.log",


rule vjepa_masking:
    input:
        cadence_inputs,
    output:
        **table_files("vjepa_masking"),
    log:
        "logs/vjepa_masking/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("vjepa_masking_table.py"),
        entries=cadence_entries,
        settings=cadence_settings,
    script:
        "../scripts/vjepa_masking_table.py"
