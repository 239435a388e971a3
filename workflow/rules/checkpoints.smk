# Stage: verified checkpoint download. The only rule that writes under resources/.


wildcard_constraints:
    name="|".join(config["checkpoints"]) or "^$",


def checkpoint_entry(wildcards):
    """The config entry of one checkpoint, plus the download settings (both are params)."""
    return {
        **config["checkpoints"][wildcards.name],
        "allow_unpinned": config["allow_unpinned"],
        **config["fetch"],
    }


rule fetch_checkpoint:
    output:
        "resources/checkpoints/{name}.pth",
    params:
        code=fingerprint("fetch_checkpoint.py"),
        entry=checkpoint_entry,
    threads: config["threads"]["fetch"]
    log:
        "logs/fetch_checkpoint/{name}.log",
    benchmark:
        "benchmarks/fetch_checkpoint/{name}.tsv"
    script:
        "../scripts/fetch_checkpoint.py"
