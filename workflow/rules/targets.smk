# Target lists: what `rule all` builds, and the output sets other stages audit (the leakage
# audit of everything, the reproducibility check).


def dataset_outputs():
    return [
        path(name, env=env)
        for env in sorted(config["scales"][SCALE]["datasets"])
        for name in ("dataset", "dataset_stats")
    ]


def pool_outputs():
    """Every pool and its costs at the configured scale."""
    return [
        path(name, env=env, split=split)
        for env, split in sorted(POOLS)
        for name in ("anchors", "candidates", "costs")
    ]


def score_outputs(models=None, envs=None):
    """Every score table of the given models (default: the configured model source)."""
    sc = config["scoring"]
    return [
        path("scores", env=env, split=split, model=model, scorer=scorer)
        for model in (models or [MODEL])
        for env in (envs or sc["envs"])
        for split in sc["splits"]
        for scorer in model_scorers(model)
    ]


def variant_outputs():
    """Encoder-swap scores (and, for local models, the undertraining sweep's); not part of the
    main job."""
    swap = [b["model"] for b in SWAP.values() if b["model"] != MODEL]
    if MODEL != "local":
        return score_outputs(swap, envs=VARIANT_ENVS)
    sweep = [
        score_outputs([model], envs=[env])
        for env in VARIANT_ENVS
        for _, model in undertraining_sweep(env)[1:]
    ]
    return score_outputs(swap, envs=VARIANT_ENVS) + [
        f for files in sweep for f in files
    ]


def plugin_outputs():
    """Every configured plug-in's score tables of the scored pools (none configured: none)."""
    return score_outputs(list(PLUGINS)) if PLUGINS else []


def probe_outputs(env):
    """Every file the probe's jobs write for one env."""
    return (
        [path("latent_features", env=env, split=s) for s in ("train", "val", "test")]
        + [path(name, env=env) for name in ("selection", "alternatives", "terminals")]
        + [probe_scores(env, name) for name in PROBE_SCORERS]
    )


def probe_scores(env, scorer):
    return path("scores", env=env, split="test", model="probe", scorer=scorer)


def diagnostic_scores(env):
    return [
        path("scores", env=env, split="test", model="diagnostic", scorer=s)
        for s in DIAGNOSTIC_SCORERS
    ]


def table_outputs(*names):
    return [path("table_csv", table=name) for name in names]


def all_targets():
    """Every table and figure the workflow defines; stages add theirs as they land."""
    local = MODEL == "local"
    figures = [*FIGURES, "masking_example", "vjepa_mirage_examples"]
    return (
        dataset_outputs()
        + pool_outputs()
        + score_outputs()
        + variant_outputs()
        + plugin_outputs()
        + [path("reproducibility"), path("leakage_all")]
        + (table_outputs("undertraining") if local else [])
        + table_outputs("official_audits", "maze_mirage", "cost_definition_sensitivity")
        + table_outputs("data_stats_comparison")
        + table_outputs("vjepa_encoder_swap", "family_decomposition")
        + table_outputs("repair")
        + [path("selection_audit"), path("reruns")]
        + table_outputs("topology_stress", "cem_budget", "paper_comparison")
        + [path("summary")]
        + table_outputs(
            "masking", "replan_k", "mirage_enrichment", "planning_diagnosis"
        )
        + table_outputs("channel_attribution")
        + table_outputs("closed_loop_gap", "vjepa_masking")
        + (table_outputs("plugin_audits") if PLUGINS else [])
        + (table_outputs("plugin_masking") if planning_plugins() else [])
        + (table_outputs("lewm_audits", "lewm_development") if LEWM else [])
        + [path(f"figure_{ext}", figure=f) for f in figures for ext in ("pdf", "png")]
    )
