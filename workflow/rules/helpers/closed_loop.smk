# Input helpers and params of the closed-loop stage's rules (closed_loop.smk).
from arcbench.planning.params import (
    CONTROL_OBJECTIVES,
    FLOOR_BASELINES,
    family_objectives,
)

# The floor baselines of the closed-loop tables (arcbench.planning.floors); the local models'
# dataset statistics give the random floor its action units, so they run under `models: local`.
FLOORS = config["closed_loop"]["floors"] if MODEL == "local" else []


def planned_study(study, wildcards):
    """A study's params as one job plans it: under the further objective its path names
    ({objective}), else its family's primary one (a control's own); the primary objective's
    jobs get the study's params unchanged."""
    objective = getattr(wildcards, "objective", None)
    objective = objective or family_objectives(config, wildcards.model)[0]
    return (
        study if objective == study["objective"] else {**study, "objective": objective}
    )


def study_spec(wildcards):
    """One env's closed-loop study at the configured scale, as plain params."""
    return planned_study(STUDIES[wildcards.env], wildcards)


def plans_oracle(wildcards):
    """Whether a diagnosis or development job also plans the simulator oracle: only under the
    primary objective of a family that is not a control (a control shares its action units
    with lewm, whose job plans it; a further objective's oracle rows would be the same).
    """
    primary = not hasattr(wildcards, "objective")
    return primary and wildcards.model not in CONTROL_OBJECTIVES


def seed_files(artifact, wildcards, studies):
    """One study's per-seed files (`artifact`), a job each, in the study's seed order; under a
    further objective where the wildcards (or an entry's) name one."""
    seeds = studies[wildcards.env]["seeds"]
    objective = getattr(wildcards, "objective", None)
    name = layout.objective_artifact(artifact, objective is None)
    where = {"env": wildcards.env, "model": wildcards.model, "objective": objective}
    return [path(name, **where, seed=s) for s in seeds]


def planned_runs():
    """(model, objective, primary) of every closed-loop run: each family under its objectives
    (arcbench.planning.params.family_objectives), its primary one first."""
    return [
        (model, objective, i == 0)
        for model in CLOSED_LOOP_MODELS
        for i, objective in enumerate(family_objectives(config, model))
    ]


def planned_path(artifact, primary, objective, **where):
    """A closed-loop artifact's path under the primary objective or a further one."""
    name = layout.objective_artifact(artifact, primary)
    return path(name, objective=objective, **where)


def run_kind(model):
    """How a table labels a run: a model, a control, or a floor baseline."""
    if model in FLOOR_BASELINES:
        return "floor"
    return "control" if model in CONTROL_OBJECTIVES else "model"


def entry_wildcards(entry):
    """An entry as the wildcards of its jobs: `objective` only under a further objective."""
    further = {} if entry.get("primary", True) else {"objective": entry["objective"]}
    return Namespace(env=entry["env"], model=entry["model"], **further)


def floor_entries(study):
    """Every closed-loop env's floor baselines on a study's episodes (`masking`, or the
    `development` episodes): their episodes, labelled as floors."""
    return [
        {
            "env": env,
            "model": baseline,
            "objective": "none",
            "kind": "floor",
            "episodes": path("floor_episodes", study=study, env=env, baseline=baseline),
        }
        for baseline in FLOORS
        for env in config["closed_loop"]["envs"]
    ]


def floor_study(wildcards):
    """The study a floor job runs on: the env's masking study, or its development episodes."""
    if wildcards.study == "development":
        return development_spec(wildcards)
    return STUDIES[wildcards.env]


def floor_stats(wildcards):
    """The action units of the random floor's Gaussian draws: the closed-loop models' dataset
    statistics (lewm's dataset where that family runs, else the stand-in's)."""
    if LEWM or "proprio_only" in CLOSED_LOOP_MODELS:
        return path("lewm_dataset_stats", env=wildcards.env)
    return path("dataset_stats", env=wildcards.env)


def pool_seeds(wildcards):
    """The seeds of every pool of the env: the episodes' seeds must be disjoint from them."""
    pools = config["scales"][SCALE]["pools"].get(wildcards.env, {})
    return {split: entry["seeds"] for split, entry in pools.items()}


def masking_entries(wildcards):
    """Every closed-loop env's episodes (and first-plan probe) under each closed-loop model and
    each of its objectives."""
    return [
        {
            "env": env,
            "model": model,
            "objective": objective,
            "primary": primary,
            "kind": run_kind(model),
            "episodes": planned_path(
                "episodes", primary, objective, env=env, model=model
            ),
            "probe": planned_path(
                "mirage_probe", primary, objective, env=env, model=model
            ),
            "official_probe": planned_path(
                "mirage_probe_official", primary, objective, env=env, model=model
            ),
        }
        for model, objective, primary in planned_runs()
        for env in config["closed_loop"]["envs"]
    ]


def table_entries(wildcards):
    """The closed-loop tables' entries: every run of `masking_entries`, then the floors."""
    return masking_entries(wildcards) + floor_entries("masking")


def planning_plugins():
    """The plug-in models the CEM planner drives (config `closed_loop: true`)."""
    return [model for model, spec in PLUGINS.items() if spec.closed_loop]


def plugin_masking_entries(wildcards):
    """Every closed-loop env's episodes under each planning plug-in (the primary objective)."""
    return [
        {
            "env": env,
            "model": model,
            "objective": config["closed_loop"]["objective"][0],
            "kind": "model",
            "episodes": path("episodes", env=env, model=model),
        }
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
        "official_tau": config["cost_sensitivity"]["useful_tau"][wildcards.env],
    }


def masking_inputs(wildcards):
    return [e["episodes"] for e in table_entries(wildcards)] + [
        leakage_file("masking", env) for env in config["closed_loop"]["envs"]
    ]


def enrichment_inputs(wildcards):
    return masking_inputs(wildcards) + entry_files(
        masking_entries(wildcards), ["probe", "official_probe"]
    )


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
    """Every diagnosed env's re-planned episodes under each closed-loop model and objective,
    then the floors on the same episodes (the masking study's, of which the diagnosis
    re-plans the first seed's first ones)."""
    envs = config["closed_loop"]["diagnosis_envs"]
    runs = [
        {
            "env": env,
            "model": model,
            "objective": objective,
            "kind": run_kind(model),
            "diagnosis": planned_path(
                "diagnosis", primary, objective, env=env, model=model
            ),
        }
        for model, objective, primary in planned_runs()
        for env in envs
    ]
    floors = [e for e in floor_entries("masking") if e["env"] in envs]
    episodes = diagnosis_settings(wildcards)["episodes"]
    return runs + [{**e, "diagnosis": e["episodes"], "first": episodes} for e in floors]
