# Stage: verified checkpoint download. The only rule that writes under resources/.


include: "helpers/checkpoints.smk"


wildcard_constraints:
    name="|".join(map(re.escape, config["checkpoints"])) or "^$",


rule fetch_checkpoint:
    output:
        P.checkpoint,
    log:
        "logs/fetch_checkpoint/{name}.log",
    benchmark:
        "benchmarks/fetch_checkpoint/{name}.tsv"
    conda:
        "../envs/arcbench.yaml"
    threads: config["threads"]["fetch"]
    params:
        threads=config["threads"]["fetch"],  # the numerics' thread count, whatever --cores
        code=fingerprint("fetch_checkpoint.py"),
        entry=checkpoint_entry,
    script:
        "../scripts/fetch_checkpoint.py"
