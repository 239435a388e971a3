# Input helpers and params of the scores stage's rules (scores.smk).


def score_settings(wildcards):
    """How a pool is scored; for official models also the released dims and DATA_STATS."""
    local = wildcards.model.startswith("local") or wildcards.model in (
        "lewm",
        "proprio_only",
    )
    backbone = swap_backbone(wildcards.model)
    source = "trained locally in this DAG" if local else "official release"
    if backbone:
        source = f"released {backbone} encoder, predictor trained in this DAG"
    settings = {
        "device": config["device"],
        "batch": config["scoring"]["batch"],
        "source": source,
        "official": {
            "alpha": config["scoring"]["alpha"],
            "ctxt_window": config["scoring"]["ctxt_window"],
        },
    }
    if wildcards.model in PLUGINS:
        spec = PLUGINS[wildcards.model]
        settings["source"] = f"plug-in {spec.factory}"
        settings["plugin"] = dataclasses.asdict(spec)
        settings["plugin_sha256"] = source_fingerprint(spec)
    if wildcards.model == "official":
        settings["official"]["arch"] = official_arch(config["official"], wildcards.env)
        settings["official"]["data_stats"] = official_data_stats(
            config["official"], wildcards.env
        )
    return settings


def model_scorers(model):
    """The score tables a model's score job writes: the configured latent objectives, or
    `plugin` for a plug-in that is a scorer rather than a latent unroller."""
    if model in PLUGINS and PLUGINS[model].kind == "scorer":
        return ["plugin"]
    return config["scoring"]["scorers"]


def score_code(wildcards):
    """The score job's code fingerprint; a plug-in's source files are part of it."""
    code = env_fingerprint("score.py")(wildcards)
    if wildcards.model in PLUGINS:
        code += "+" + source_fingerprint(PLUGINS[wildcards.model])
    return code


def plugin_code(wildcards):
    """Folders the trace counts as code: the plug-in's sources (none for built-in models)."""
    if wildcards.model not in PLUGINS:
        return []
    spec = PLUGINS[wildcards.model]
    return sorted({str(f.parent) for f in plugin_source_files(spec)})


def reproducibility_tables(wildcards):
    """One entry per stored official_l2 score table: the files and settings to re-score it."""
    entries = []
    for env in config["scoring"]["envs"]:
        for split in config["scoring"]["splits"]:
            w = Namespace(env=env, split=split, model=MODEL)
            entries.append(
                {
                    "env": env,
                    "scorer": "official_l2",
                    "scores": path(
                        "scores",
                        env=env,
                        split=split,
                        model=MODEL,
                        scorer="official_l2",
                    ),
                    "anchors": path("anchors", env=env, split=split),
                    "candidates": path("candidates", env=env, split=split),
                    **model_files(w),
                    "settings": score_settings(w),
                }
            )
    return entries


def reproducibility_inputs(wildcards):
    keys = ("scores", "anchors", "candidates", "encoder", "predictor")
    return entry_files(reproducibility_tables(wildcards), keys)
