# Input helpers and params of the candidates stage's rules (candidates.smk).


def pool_spec(wildcards):
    """The pool of one env x split at the configured scale, as plain params."""
    return POOLS[(wildcards.env, wildcards.split)].as_params()


def useful_tau(wildcards):
    return config["envs"]["useful_tau"][wildcards.env]


def lock_file(wildcards):
    """The committed lock of the test split (a missing one is reported by the job)."""
    if wildcards.split != "test":
        return []
    lock = LOCKS / SCALE / f"{wildcards.env}.json"
    return [str(lock)] if lock.is_file() else []


def lock_settings(wildcards):
    return {"dir": str(LOCKS), "scale": SCALE}


def official_useful_tau(wildcards):
    """The `useful` threshold of the official costs, in their units."""
    return config["cost_sensitivity"]["useful_tau"][wildcards.env]
