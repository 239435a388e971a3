# Stage: verified checkpoint download. The only rule that writes under resources/.


def checkpoint_entry(wildcards):
    """The config entry of one checkpoint, plus the download settings (both are params)."""
    return {
        **config["checkpoints"][wildcards.name],
        "allow_unpinned": config["allow_unpinned"],
        **config["fetch"],
    }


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
        code=fingerprint("fetch_checkpoint.py"),
        entry=checkpoint_entry,
    script:
        "../scripts/fetch_checkpoint.py"
