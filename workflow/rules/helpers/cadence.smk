# Input helpers and params of the cadence stage's rules (cadence.smk).


def cadence_spec(wildcards):
    """One env's cadence study at the configured scale, as plain params."""
    return CADENCE[wildcards.env]


def cadence_entries(wildcards):
    """Every env x backbone of the encoder swap's closed loop."""
    return [
        {
            "env": env,
            "backbone": name,
            "label": b["label"],
            "key": b["key"],
            "model": b["model"],
            "episodes": path("cadence_episodes", env=env, model=b["model"]),
        }
        for env in VARIANT_ENVS
        for name, b in SWAP.items()
    ]


def cadence_inputs(wildcards):
    return [e["episodes"] for e in cadence_entries(wildcards)] + [
        leakage_file("cadence", env) for env in VARIANT_ENVS
    ]


def cadence_settings(wildcards):
    return {"level": config["audits"]["level"], "floor": config["cadence"]["floor"]}
