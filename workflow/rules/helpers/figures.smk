# Input helpers and params of the figures stage's rules (figures.smk).


def examples_entries(wildcards):
    """The test pools of Push-T and MetaWorld scored by the examples' backbone variant."""
    return pool_entries(VARIANT_ENVS, [backbone_model(config["examples"]["variant"])])


def examples_settings(wildcards):
    ex = config["examples"]
    return {
        "frames": ex["frames"],
        "size": ex["size"],
        "label": f"{BACKBONES[ex['variant']]} + official_l2",
        "env_settings": pool_env_settings(config),
    }
