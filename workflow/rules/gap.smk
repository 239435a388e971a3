# Stage: the fixed-candidate-to-closed-loop gap (paper section 5.2) - the action-only probe,
# fitted on train prefixes, in the CEM loop (pure and mixed) against raw CEM on paired episodes.


include: "helpers/gap.smk"


rule gap_probe:
    input:
        unpack(gap_probe_inputs),
    output:
        P.gap_probe,
    log:
        "logs/gap_probe/{env}.log",
    benchmark:
        "benchmarks/gap_probe/{env}.tsv"
    conda:
        "../envs/arcbench.yaml"
    params:
        code=env_fingerprint("gap_probe.py"),
        env_settings=env_settings,
        trace=True,  # record the files it opens, for the leakage audit (train costs only)
    script:
        "../scripts/gap_probe.py"


rule gap_episodes:
    input:
        unpack(model_files),
        probe=P.gap_probe,
    output:
        episodes=P.gap_episodes,
        trajectories=P.gap_trajectories,
    log:
        "logs/gap_episodes/{env}/{model}/{planner}.log",
    benchmark:
        "benchmarks/gap_episodes/{env}/{model}/{planner}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("gap_episodes.py"),
        gap=gap_spec,
        pool_seeds=pool_seeds,
        probe=config["gap"]["probe"],
        settings=score_settings,
        env_settings=env_settings,
        seed=config["seed"],
        trace=True,  # record the files it opens, for the leakage audit
    script:
        "../scripts/gap_episodes.py"


rule closed_loop_gap:
    input:
        gap_inputs,
    output:
        **table_files("closed_loop_gap"),
    log:
        "logs/closed_loop_gap/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("closed_loop_gap_table.py"),
        entries=gap_entries,
        settings=audit_settings,
    script:
        "../scripts/closed_loop_gap_table.py"
