# Input helpers and params of the leakage stage's rules (leakage.smk).


def leakage_file(model, env):
    """The leakage audit of the score job of `model` on `env`'s pools; a table that reads
    those score tables depends on it."""
    return path("leakage", model=model, env=env)


def leakage_files(entries):
    """The leakage audits of the score tables named in a table's entries."""
    pairs = sorted({(entry["model"], entry["env"]) for entry in entries})
    return [leakage_file(model, env) for model, env in pairs]


def leakage_inputs(wildcards):
    """The audited artifacts: one model x env's score tables (for `probe`: everything the
    probe's jobs wrote), or every one in the DAG."""
    if not hasattr(wildcards, "model"):
        return (
            score_outputs()
            + variant_outputs()
            + plugin_outputs()
            + [e["episodes"] for e in plugin_masking_entries(wildcards)]
            + [f for env in config["probe"]["envs"] for f in probe_outputs(env)]
            + [f for env in TOPOLOGY_ENVS for f in diagnostic_scores(env)]
            + [e[k] for e in masking_entries(wildcards) for k in ("episodes", "probe")]
            + [f for env in config["gap"]["envs"] for f in gap_outputs(env)]
            + [e["episodes"] for e in cadence_entries(wildcards)]
        )
    if wildcards.model == "probe":
        return probe_outputs(wildcards.env)
    if wildcards.model == "diagnostic":
        return diagnostic_scores(wildcards.env)
    if wildcards.model == "gap":  # the probe's train data and every planner's episodes
        return gap_outputs(wildcards.env)
    if wildcards.model == "masking":  # the planner's episodes, and its diagnostic probe
        where = {"env": wildcards.env, "model": MODEL}
        return [path("episodes", **where), path("mirage_probe", **where)]
    if (
        wildcards.model == "cadence"
    ):  # the planner's episodes with each swapped backbone
        return [
            e["episodes"]
            for e in cadence_entries(wildcards)
            if e["env"] == wildcards.env
        ]
    files = score_outputs([wildcards.model], envs=[wildcards.env])
    if (
        wildcards.model in planning_plugins()
        and wildcards.env in config["closed_loop"]["envs"]
    ):
        files.append(
            path("episodes", env=wildcards.env, model=wildcards.model)
        )  # planned too
    return files
