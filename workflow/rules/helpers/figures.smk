# Input helpers and params of the figures stage's rules (figures.smk).


def examples_backbone():
    """The encoder-swap backbone whose picks the examples show, for the model source."""
    return SWAP[config["examples"]["backbone"][config["models"]]]


def examples_entries(wildcards):
    """The test pools of Push-T and MetaWorld scored by the examples' backbone."""
    return pool_entries(VARIANT_ENVS, [examples_backbone()["model"]])


def examples_settings(wildcards):
    ex = config["examples"]
    return {
        "frames": ex["frames"],
        "size": ex["size"],
        "label": f"{examples_backbone()['label']} + official_l2",
        "env_settings": pool_env_settings(config),
    }
