# Input helpers and params of the closed-loop gap's rules (gap.smk).


def gap_probe_inputs(wildcards):
    """The train pool the action-only probe is fitted on, and its costs (train only)."""
    return {
        name: path(name, env=wildcards.env, split="train")
        for name in ("anchors", "candidates", "costs")
    }


def gap_spec(wildcards):
    """One planner's episodes of the gap study at the configured scale, as plain params."""
    return GAP[(wildcards.env, wildcards.planner)]


def gap_entries(wildcards):
    """Every gap env x planner's episodes under each closed-loop model (not the controls: the
    gap study plans the primary objective, which a control has no latent for)."""
    return [
        {
            "env": env,
            "planner": planner,
            "model": model,
            "episodes": path("gap_episodes", env=env, model=model, planner=planner),
        }
        for model in CLOSED_LOOP_MODELS
        if model not in CONTROL_OBJECTIVES
        for env, planner in GAP
    ]


def gap_inputs(wildcards):
    return [e["episodes"] for e in gap_entries(wildcards)] + [
        leakage_file("gap", env) for env in config["gap"]["envs"]
    ]


def gap_outputs(env):
    """Every file the gap's jobs write for one env (the leakage audit reads their records)."""
    return [path("gap_probe", env=env)] + [
        e["episodes"] for e in gap_entries(None) if e["env"] == env
    ]
