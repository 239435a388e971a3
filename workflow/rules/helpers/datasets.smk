# Input helpers and params of the datasets stage's rules (datasets.smk).


def dataset_spec(wildcards):
    """Size of one env's offline dataset at the configured scale."""
    entry = config["scales"][SCALE]["datasets"][wildcards.env]
    return {"env": wildcards.env, "image_size": config["envs"]["image_size"], **entry}


def dev_dataset_spec(wildcards):
    """One env's development dataset: its training dataset's spec and size of its own, from a
    random stream of its own (held out from training and never scored)."""
    return {
        **dataset_spec(wildcards),
        "trajectories": config["scales"][SCALE]["training"]["heldout_trajectories"],
        "stream": "predictor_dev",
    }
