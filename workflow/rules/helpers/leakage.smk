# Input helpers and params of the leakage stage's rules (leakage.smk).


def leakage_file(model, env):
    """The leakage audit of the score job of `model` on `env`'s pools; a table that reads
    those score tables depends on it."""
    return path("leakage", model=model, env=env)


def leakage_files(entries):
    """The leakage audits of the score tables named in a table's entries."""
    pairs = sorted({(entry["model"], entry["env"]) for entry in entries})
    return [leakage_file(model, env) for model, env in pairs]


def planned_episodes(entries, artifact="episodes_seed", studies=None):
    """The per-seed episode files of closed-loop entries: the traced planner jobs wrote them
    (a study's merged episodes come from an untraced merge of these)."""
    studies = STUDIES if studies is None else studies
    return [
        f for e in entries for f in seed_files(artifact, entry_wildcards(e), studies)
    ]


def leakage_inputs(wildcards):
    """The audited artifacts: one model x env's score tables (for `probe`: everything the
    probe's jobs wrote), or every one in the DAG."""
    if not hasattr(wildcards, "model"):
        return (
            score_outputs()
            + (score_outputs(["lewm"]) if LEWM else [])
            + variant_outputs()
            + plugin_outputs()
            + planned_episodes(plugin_masking_entries(wildcards))
            + [f for env in config["probe"]["envs"] for f in probe_outputs(env)]
            + [f for env in TOPOLOGY_ENVS for f in diagnostic_scores(env)]
            + planned_episodes(masking_entries(wildcards))
            + entry_files(masking_entries(wildcards), ["probe", "official_probe"])
            + [f for env in config["gap"]["envs"] for f in gap_outputs(env)]
            + planned_episodes(
                cadence_entries(wildcards), "cadence_episodes_seed", CADENCE
            )
        )
    if wildcards.model == "probe":
        return probe_outputs(wildcards.env)
    if wildcards.model == "diagnostic":
        return diagnostic_scores(wildcards.env)
    if wildcards.model == "gap":  # the probe's train data and every planner's episodes
        return gap_outputs(wildcards.env)
    if wildcards.model == "masking":  # the planner's episodes, and its diagnostic probe
        where = [e for e in masking_entries(wildcards) if e["env"] == wildcards.env]
        return planned_episodes(where) + entry_files(where, ["probe", "official_probe"])
    if (
        wildcards.model == "cadence"
    ):  # the planner's episodes with each swapped backbone
        entries = [e for e in cadence_entries(wildcards) if e["env"] == wildcards.env]
        return planned_episodes(entries, "cadence_episodes_seed", CADENCE)
    files = score_outputs([wildcards.model], envs=[wildcards.env])
    if (
        wildcards.model in planning_plugins()
        and wildcards.env in config["closed_loop"]["envs"]
    ):
        files += planned_episodes(
            [{"env": wildcards.env, "model": wildcards.model}]
        )  # planned too
    return files
