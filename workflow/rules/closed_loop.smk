# Stage: the closed loop - the CEM planner on the frozen world model in the real simulators,
# paired episodes at every replan interval k (Table 6, Figure 5).


include: "helpers/closed_loop.smk"


wildcard_constraints:
    objective="official_l2|l1|repr_sim|visual_l2",  # a further objective's folder
    baseline="|".join(FLOOR_BASELINES),
    study="masking|development",


rule masking_episodes:
    input:
        unpack(model_files),
    output:
        episodes=P.episodes_seed,
        trajectories=P.trajectories_seed,
    log:
        "logs/masking_episodes/{env}/{model}/seed{seed}.log",
    benchmark:
        "benchmarks/masking_episodes/{env}/{model}/seed{seed}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("closed_loop_episodes.py"),
        study=study_spec,
        pool_seeds=pool_seeds,
        settings=score_settings,
        env_settings=env_settings,
        seed=config["seed"],
        trace=True,  # record the files it opens, for the leakage audit
        plugin_code=plugin_code,  # a plug-in's source folders count as code in the trace
    script:
        "../scripts/closed_loop_episodes.py"


# The same episodes under a further objective of closed_loop.objective (the first keeps the
# paths above): study_spec reads the objective off the path.
use rule masking_episodes as masking_episodes_objective with:
    output:
        episodes=P.episodes_seed_objective,
        trajectories=P.trajectories_seed_objective,
    log:
        "logs/masking_episodes/{env}/{model}/{objective}/seed{seed}.log",
    benchmark:
        "benchmarks/masking_episodes/{env}/{model}/{objective}/seed{seed}.tsv"


# One job per episode seed (above), merged into the study's files that every table reads.
rule masking_merge:
    input:
        episodes=lambda wildcards: seed_files("episodes_seed", wildcards, STUDIES),
        trajectories=lambda wildcards: seed_files(
            "trajectories_seed", wildcards, STUDIES
        ),
    output:
        episodes=P.episodes,
        trajectories=P.trajectories,
    log:
        "logs/masking_merge/{env}/{model}.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("merge_episodes.py"),
    script:
        "../scripts/merge_episodes.py"


use rule masking_merge as masking_merge_objective with:
    output:
        episodes=P.episodes_objective,
        trajectories=P.trajectories_objective,
    log:
        "logs/masking_merge/{env}/{model}/{objective}.log",


# The floor baselines (arcbench.planning.floors) on a study's episodes: no model, no k.
rule floor_episodes:
    input:
        stats=floor_stats,
    output:
        episodes=P.floor_episodes,
        trajectories=P.floor_trajectories,
    log:
        "logs/floor_episodes/{study}/{env}/{baseline}.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=env_fingerprint("floor_episodes.py"),
        study=floor_study,
        env_settings=env_settings,
        seed=config["seed"],
    script:
        "../scripts/floor_episodes.py"


rule masking:
    input:
        masking_inputs,
    output:
        **table_files("masking"),
    log:
        "logs/masking/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("masking_table.py"),
        entries=table_entries,
        settings=audit_settings,
    script:
        "../scripts/masking_table.py"


# Plug-ins the planner drives (closed_loop: true): Table 6's rows, by the same script.
use rule masking as plugin_masking with:
    input:
        plugin_masking_inputs,
    output:
        **table_files("plugin_masking"),
    log:
        "logs/plugin_masking/all.log",
    params:
        code=fingerprint("masking_table.py"),
        entries=plugin_masking_entries,
        settings=audit_settings,


# Which channel plans: the runs of each env compared pairwise on the same episodes.
rule channel_attribution:
    input:
        masking_inputs,
    output:
        **table_files("channel_attribution"),
    log:
        "logs/channel_attribution/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("channel_attribution.py"),
        entries=table_entries,
        settings=audit_settings,
    script:
        "../scripts/channel_attribution.py"


rule replan_k:
    input:
        masking_inputs,
    output:
        path("table_csv", table="replan_k"),
    log:
        "logs/replan_k/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("replan_k_table.py"),
        entries=table_entries,
        settings=audit_settings,
    script:
        "../scripts/replan_k_table.py"


rule mirage_probe:
    input:
        unpack(model_files),
    output:
        probe=P.mirage_probe,
        official=P.mirage_probe_official,
    log:
        "logs/mirage_probe/{env}/{model}.log",
    benchmark:
        "benchmarks/mirage_probe/{env}/{model}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("mirage_probe.py"),
        study=study_spec,
        pool=probe_pool,
        settings=score_settings,
        env_settings=env_settings,
        seed=config["seed"],
    script:
        "../scripts/mirage_probe.py"


use rule mirage_probe as mirage_probe_objective with:
    output:
        probe=P.mirage_probe_objective,
        official=P.mirage_probe_official_objective,
    log:
        "logs/mirage_probe/{env}/{model}/{objective}.log",
    benchmark:
        "benchmarks/mirage_probe/{env}/{model}/{objective}.tsv"


rule mirage_enrichment:
    input:
        enrichment_inputs,
    output:
        path("table_csv", table="mirage_enrichment"),
    log:
        "logs/mirage_enrichment/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("mirage_enrichment.py"),
        entries=masking_entries,
        settings=audit_settings,
    script:
        "../scripts/mirage_enrichment.py"


rule figure_masking_example:
    input:
        episodes=path("episodes", env=config["closed_loop"]["envs"][0], model=MODEL),
        trajectories=path(
            "trajectories", env=config["closed_loop"]["envs"][0], model=MODEL
        ),
    output:
        pdf=path("figure_pdf", figure="masking_example"),
        png=path("figure_png", figure="masking_example"),
    log:
        "logs/figure_masking_example/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        # the script's imports plus the simulator it replays the episode in
        code=fingerprint(
            "figure_masking_example.py", ENV_MODULES[config["closed_loop"]["envs"][0]]
        ),
        settings=filmstrip_settings,
    script:
        "../scripts/figure_masking_example.py"


rule planning_diagnosis:
    input:
        unpack(model_files),
    output:
        P.diagnosis,
    log:
        "logs/planning_diagnosis/{env}/{model}.log",
    benchmark:
        "benchmarks/planning_diagnosis/{env}/{model}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["score"]
    resources:
        gpu=GPUS,
    params:
        threads=config["threads"]["score"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("planning_diagnosis.py"),
        study=study_spec,
        diagnosis=diagnosis_settings,
        oracle=plans_oracle,
        settings=score_settings,
        env_settings=env_settings,
        seed=config["seed"],
    script:
        "../scripts/planning_diagnosis.py"


use rule planning_diagnosis as planning_diagnosis_objective with:
    output:
        P.diagnosis_objective,
    log:
        "logs/planning_diagnosis/{env}/{model}/{objective}.log",
    benchmark:
        "benchmarks/planning_diagnosis/{env}/{model}/{objective}.tsv"


rule planning_diagnosis_table:
    input:
        lambda wildcards: [e["diagnosis"] for e in diagnosis_entries(wildcards)],
    output:
        **table_files("planning_diagnosis"),
    log:
        "logs/planning_diagnosis_table/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("planning_diagnosis_table.py"),
        entries=diagnosis_entries,
        settings=audit_settings,
    script:
        "../scripts/planning_diagnosis_table.py"
