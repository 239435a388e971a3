# Input helpers and params of the closed-loop stage's rules (closed_loop.smk).


def study_spec(wildcards):
    """One env's closed-loop study at the configured scale, as plain params."""
    return STUDIES[wildcards.env]


def seed_files(artifact, wildcards, studies):
    """One study's per-seed files (`artifact`), a job each, in the study's seed order."""
    seeds = studies[wildcards.env]["seeds"]
    return [
        path(artifact, env=wildcards.env, model=wildcards.model, seed=s) for s in seeds
    ]


def pool_seeds(wildcards):
    """The seeds of every pool of the env: the episodes' seeds must be disjoint from them."""
    pools = config["scales"][SCALE]["pools"].get(wildcards.env, {})
    return {split: entry["seeds"] for split, entry in pools.items()}


def masking_entries(wildcards):
    """Every closed-loop env's episodes (and first-plan probe) under each closed-loop model."""
    return [
        {
            "env": env,
            "model": model,
            "episodes": path("episodes", env=env, model=model),
            "probe": path("mirage_probe", env=env, model=model),
        }
        for model in CLOSED_LOOP_MODELS
        for env in config["closed_loop"]["envs"]
    ]


def planning_plugins():
    """The plug-in models the CEM planner drives (config `closed_loop: true`)."""
    return [model for model, spec in PLUGINS.items() if spec.closed_loop]


def plugin_masking_entries(wildcards):
    """Every closed-loop env's episodes under each planning plug-in."""
    return [
        {"env": env, "model": model, "episodes": path("episodes", env=env, model=model)}
        for model in planning_plugins()
        for env in config["closed_loop"]["envs"]
    ]


def plugin_masking_inputs(wildcards):
    entries = plugin_masking_entries(wildcards)
    return [e["episodes"] for e in entries] + leakage_files(entries)


def probe_pool(wildcards):
    """The fixed candidates of the first-plan probe: the env's pool families and horizon."""
    envs = config["envs"]
    return {
        "families": envs["families"][wildcards.env],
        "horizon": envs["horizon"],
        "tau": envs["useful_tau"][wildcards.env],
    }


def masking_inputs(wildcards):
    return [e["episodes"] for e in masking_entries(wildcards)] + [
        leakage_file("masking", env) for env in config["closed_loop"]["envs"]
    ]


def enrichment_inputs(wildcards):
    return masking_inputs(wildcards) + [e["probe"] for e in masking_entries(wildcards)]


def filmstrip_settings(wildcards):
    """The masking filmstrip: the first closed-loop env (the paper's PointMaze by default)."""
    return {
        "env": config["closed_loop"]["envs"][0],
        "model": MODEL,
        "frames": config["examples"]["frames"],
        "size": config["examples"]["size"],
        "env_settings": pool_env_settings(config),
    }


def diagnosis_settings(wildcards):
    """The planning diagnosis' episodes and the official CEM budget at the configured scale."""
    return config["scales"][SCALE]["closed_loop"]["diagnosis"]


def diagnosis_entries(wildcards):
    """Every diagnosed env's re-planned episodes under each closed-loop model."""
    return [
        {
            "env": env,
            "model": model,
            "diagnosis": path("diagnosis", env=env, model=model),
        }
        for model in CLOSED_LOOP_MODELS
        for env in config["closed_loop"]["diagnosis_envs"]
    ]
