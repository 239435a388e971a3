# Input helpers and params of the end-to-end JEPA's rules (lewm.smk).


def lewm_counts():
    return config["scales"][SCALE]["lewm"]


def lewm_dataset_spec(wildcards):
    """Size of one env's lewm dataset, drawn from a random stream of its own."""
    entry = lewm_counts()["datasets"][wildcards.env]
    return {
        "env": wildcards.env,
        "image_size": config["envs"]["image_size"],
        "stream": "lewm_dataset",
        **entry,
    }


def lewm_settings(wildcards):
    """Recipe and budget of one env's end-to-end JEPA (arcbench.models.lewm_training)."""
    lewm = config["lewm"]
    return {
        "arch": lewm["arch"],
        "steps": lewm_counts()["steps"][wildcards.env],
        "batch": lewm["batch"],
        "lr": lewm["lr"],
        "rollout_steps": lewm["rollout_steps"],
        "sigreg_weight": lewm["sigreg"]["weight"],
        "projections": lewm["sigreg"]["projections"],
        "knots": lewm["sigreg"]["knots"],
        "val_fraction": lewm["val_fraction"],
        "seed": config["seed"],
        "device": config["device"],
    }


def development_spec(wildcards):
    """The env's development episodes: the masking study's env, steps, objective and CEM
    budget on the development seed, `dev_episodes` of them."""
    study = {
        **STUDIES[wildcards.env],
        "seeds": [config["lewm"]["dev_seed"]],
        "episodes": lewm_counts()["dev_episodes"][wildcards.env],
    }
    return planned_study(study, wildcards) if hasattr(wildcards, "model") else study


def closed_loop_seeds(wildcards):
    """The episode seeds of every closed-loop study (the development seed must differ)."""
    counts = config["scales"][SCALE]
    return {
        "closed_loop": counts["closed_loop"]["seeds"],
        "cadence": counts["cadence"]["seeds"],
    }


def lewm_envs():
    """The envs the end-to-end JEPA is trained on: every scored and closed-loop env."""
    return sorted({*config["scoring"]["envs"], *config["closed_loop"]["envs"]})


# The families whose development episodes are kept: the end-to-end JEPA and its control.
DEVELOPED = ("lewm", "proprio_only")


def development_entries(wildcards):
    """The development episodes of the end-to-end JEPA under each of its objectives and of
    its proprio-only control, then the floors on the same episodes."""
    runs = [
        {
            "env": env,
            "model": model,
            "objective": objective,
            "kind": run_kind(model),
            "diagnosis": planned_path(
                "lewm_dev", primary, objective, env=env, model=model
            ),
        }
        for model, objective, primary in planned_runs()
        if model in DEVELOPED
        for env in config["closed_loop"]["envs"]
    ]
    floors = [{**e, "diagnosis": e["episodes"]} for e in floor_entries("development")]
    return runs + floors


def lewm_audits_entries(wildcards):
    """Every scored env's test pool under the end-to-end JEPA with the official L2, then with
    its visual-only form (alpha 0) where that scorer is configured."""
    envs = config["scoring"]["envs"]
    rows = pool_entries(envs, ["lewm"])
    if "visual_l2" in config["scoring"]["scorers"]:
        rows += pool_entries(envs, ["lewm"], scorer="visual_l2")
    return rows
