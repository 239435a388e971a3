# Input helpers and params of the datasets stage's rules (datasets.smk).


def dataset_spec(wildcards):
    """Size of one env's offline dataset at the configured scale."""
    entry = config["scales"][SCALE]["datasets"][wildcards.env]
    return {"env": wildcards.env, "image_size": config["envs"]["image_size"], **entry}
