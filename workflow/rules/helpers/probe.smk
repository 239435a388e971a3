# Input helpers and params of the probe stage's rules (probe.smk).


def probe_model_files(wildcards):
    """The frozen world model whose latents the probe's hard baseline reads."""
    return model_files(Namespace(env=wildcards.env, model=MODEL))


def probe_score_settings(wildcards):
    return score_settings(Namespace(env=wildcards.env, model=MODEL))


def probe_split_files(splits, costs):
    """Input function: anchors, candidates and latent features (and costs) of some splits."""

    def files(wildcards):
        out = {}
        for split in splits:
            where = {"env": wildcards.env, "split": split}
            out[f"{split}_anchors"] = path("anchors", **where)
            out[f"{split}_candidates"] = path("candidates", **where)
            out[f"{split}_latent"] = path("latent_features", **where)
            if costs:
                out[f"{split}_costs"] = path("costs", **where)
        return out

    return files


def probe_settings(wildcards):
    """The probe grid and this env's hard-baseline grid."""
    return {
        "grid": config["probe"]["grid"],
        "hard": config["probe"]["hard"][wildcards.env],
    }


def selection_audit_entries(wildcards):
    return [
        {
            "env": env,
            "selection": path("selection", env=env),
            "alternatives": path("alternatives", env=env),
            "costs": path("costs", env=env, split="test"),
        }
        for env in config["probe"]["envs"]
    ]


def selection_audit_inputs(wildcards):
    keys = ("selection", "alternatives", "costs")
    return entry_files(selection_audit_entries(wildcards), keys) + [
        leakage_file("probe", env) for env in config["probe"]["envs"]
    ]


def probe_rerun_entries(wildcards):
    """Per probe domain, every split's pool files and latent features, and the locked
    evaluation's stored test score tables."""
    entries = []
    for env in config["probe"]["envs"]:
        files = probe_split_files(("train", "val", "test"), costs=True)(
            Namespace(env=env)
        )
        stored = {n: probe_scores(env, n) for n in PROBE_SCORERS}
        entries.append({"env": env, **files, **stored})
    return entries


def probe_rerun_inputs(wildcards):
    entries = probe_rerun_entries(wildcards)
    return sorted({v for e in entries for k, v in e.items() if k != "env"})
