# Input helpers and params of the checkpoints stage's rules (checkpoints.smk).


def checkpoint_entry(wildcards):
    """The config entry of one checkpoint, plus the download settings (both are params)."""
    return {
        **config["checkpoints"][wildcards.name],
        "allow_unpinned": config["allow_unpinned"],
        **config["fetch"],
    }
