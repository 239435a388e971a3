# Stage: anchors and fixed candidate pools, and - as a separate artifact - their executed costs.


include: "helpers/candidates.smk"


rule candidate_pool:
    input:
        lock=lock_file,
    output:
        anchors=P.anchors,
        candidates=P.candidates,
    log:
        "logs/candidate_pool/{env}/{split}.log",
    benchmark:
        "benchmarks/candidate_pool/{env}/{split}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["candidates"]
    params:
        threads=config["threads"]["candidates"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("candidate_pool.py"),
        spec=pool_spec,
        seed=config["seed"],
        env_settings=env_settings,
        lock=lock_settings,
    script:
        "../scripts/candidate_pool.py"


rule candidate_costs:
    input:
        anchors=P.anchors,
        candidates=P.candidates,
    output:
        P.costs,
    log:
        "logs/candidate_costs/{env}/{split}.log",
    benchmark:
        "benchmarks/candidate_costs/{env}/{split}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["costs"]
    params:
        threads=config["threads"]["costs"],  # the numerics' thread count, whatever --cores
        code=env_fingerprint("candidate_costs.py"),
        env_settings=env_settings,
        tau=useful_tau,
    script:
        "../scripts/candidate_costs.py"


# The official evaluation's cost of the executed terminals (a sensitivity of Table 2 to the cost
# definition): its own held-out artifact, so costs.parquet stays as it is.
rule official_costs:
    input:
        anchors=P.anchors,
        costs=P.costs,
    output:
        P.official_costs,
    log:
        "logs/official_costs/{env}/{split}.log",
    wildcard_constraints:
        env="|".join(OFFICIAL_COST_ENVS),
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("official_costs.py"),
        tau=official_useful_tau,
    script:
        "../scripts/official_costs.py"
