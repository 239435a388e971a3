# Input helpers and params of the tables stage's rules (tables.smk).


def table_files(name):
    """The CSV and TeX of one result table."""
    return {"csv": path("table_csv", table=name), "tex": path("table_tex", table=name)}


def pool_entries(envs, models, scorer="official_l2"):
    """The test-split score table of each env x model with the pool files it is audited on."""
    return [
        {
            "env": env,
            "model": model,
            "scores": path("scores", env=env, split="test", model=model, scorer=scorer),
            **{
                k: path(k, env=env, split="test")
                for k in ("costs", "anchors", "candidates")
            },
        }
        for env in envs
        for model in models
    ]


def audited_files(entries):
    """A table's inputs: its entries' files plus the leakage audit of each model it reads."""
    keys = ("scores", "costs", "anchors", "candidates")
    return entry_files(entries, keys) + leakage_files(entries)


def undertraining_sweep(env):
    """(epochs, model) of one env's main predictor and of each sweep budget other than its own."""
    training = config["scales"][SCALE]["training"]
    sweep = [(e, f"local_ep{e}") for e in swept_epochs(training, env)]
    return [(per_env(training["predictor_epochs"], env), "local"), *sweep]


def undertraining_entries(wildcards):
    """The main predictor and every sweep predictor of Push-T and MetaWorld, on the test split,
    with the env's held-out losses on its development data."""
    variant = config["local_models"]["variant"]
    return [
        {
            **entry,
            "epochs": epochs,
            "heldout": path("heldout_losses", env=env, variant=variant),
        }
        for env in VARIANT_ENVS
        for epochs, model in undertraining_sweep(env)
        for entry in pool_entries([env], [model])
    ]


def undertraining_inputs(wildcards):
    entries = undertraining_entries(wildcards)
    files = entry_files(entries, ("scores", "costs", "heldout"))
    return files + leakage_files(entries)


def official_audits_entries(wildcards):
    """Push-T and MetaWorld test pools scored by the configured model with the official L2."""
    return pool_entries(("pusht", "metaworld"), [MODEL])


def cost_sensitivity_entries(wildcards):
    """Every scored env with an official cost, under the configured model, with the official
    costs of its test pool."""
    envs = [env for env in config["scoring"]["envs"] if env in OFFICIAL_COST_ENVS]
    return [
        {
            **entry,
            "official_costs": path("official_costs", env=entry["env"], split="test"),
        }
        for entry in pool_entries(envs, [MODEL])
    ]


def cost_sensitivity_inputs(wildcards):
    entries = cost_sensitivity_entries(wildcards)
    return audited_files(entries) + entry_files(entries, ("official_costs",))


def stats_comparison_inputs(wildcards):
    """The dataset statistics of every released env with a dataset at this scale, by env."""
    datasets = config["scales"][SCALE]["datasets"]
    return {
        env: path("dataset_stats", env=env)
        for env in OFFICIAL_COST_ENVS
        if env in datasets
    }


def plugin_audits_entries(wildcards):
    """Every scored env's test pool under each plug-in (Table 2's columns): a latent plug-in
    with the official L2 objective, a scorer plug-in with its own scores."""
    return [
        {**entry, "plugin": PLUGINS[model].name}
        for model in PLUGINS
        for entry in pool_entries(
            config["scoring"]["envs"],
            [model],
            scorer="plugin" if PLUGINS[model].kind == "scorer" else "official_l2",
        )
    ]


def maze_mirage_entries(wildcards):
    """PointMaze and Wall test pools scored by the configured model with the official L2."""
    return pool_entries(("pointmaze", "wall"), [MODEL])


def encoder_swap_entries(wildcards):
    """Push-T and MetaWorld test pools scored by every backbone of the encoder swap (the local
    stand-ins, or the released encoders under predictors trained here)."""
    return [
        {**entry, "backbone": name, "label": b["label"], "key": b["key"]}
        for name, b in SWAP.items()
        for entry in pool_entries(VARIANT_ENVS, [b["model"]])
    ]


def audited(entries_of):
    """Input function: the audited files of a table's entries."""
    return lambda wildcards: audited_files(entries_of(wildcards))


def comparison_tables(wildcards=None):
    """Our tables that the paper comparison reads, by the name the paper data file uses."""
    names = ["official_audits", "maze_mirage", "repair", "topology_stress"]
    names += ["masking", "mirage_enrichment", "replan_k", "closed_loop_gap"]
    names += ["vjepa_encoder_swap", "vjepa_masking"]
    return {name: path("table_csv", table=name) for name in names}


def topology_entries(wildcards):
    return [
        {
            "env": env,
            "scorer": scorer,
            # the pools' env is layout + protocol (arcbench.envs.registry)
            **dict(zip(("layout", "protocol"), topology_protocol(env))),
            "scores": path(
                "scores", env=env, split="test", model="diagnostic", scorer=scorer
            ),
            "costs": path("costs", env=env, split="test"),
            "anchors": path("anchors", env=env, split="test"),
        }
        for env in TOPOLOGY_ENVS
        for scorer in DIAGNOSTIC_SCORERS
    ]


def topology_inputs(wildcards):
    keys = ("scores", "costs", "anchors")
    return entry_files(topology_entries(wildcards), keys) + [
        leakage_file("diagnostic", env) for env in TOPOLOGY_ENVS
    ]


def repair_entries(wildcards):
    """Per probe domain: test costs, the probe's score tables and predicted terminals, and the
    raw latent scorer's table."""
    return [
        {
            "env": env,
            "costs": path("costs", env=env, split="test"),
            "terminals": path("terminals", env=env),
            "latent": path(
                "scores", env=env, split="test", model=MODEL, scorer="official_l2"
            ),
            **{n: probe_scores(env, n) for n in PROBE_SCORERS},
        }
        for env in config["probe"]["envs"]
    ]


def repair_inputs(wildcards):
    keys = ("costs", "terminals", "latent", *PROBE_SCORERS)
    envs = config["probe"]["envs"]
    return entry_files(repair_entries(wildcards), keys) + [
        leakage_file(model, env) for env in envs for model in ("probe", MODEL)
    ]


def budget_entries(wildcards):
    """Per budget domain: test costs and the cached test score table of each audited scorer."""
    where = {name: "probe" for name in PROBE_SCORERS}
    return [
        {
            "env": env,
            "costs": path("costs", env=env, split="test"),
            "scores": {
                s: path(
                    "scores", env=env, split="test", model=where.get(s, MODEL), scorer=s
                )
                for s in config["budget"]["scorers"]
            },
        }
        for env in config["budget"]["envs"]
    ]


def budget_inputs(wildcards):
    entries = budget_entries(wildcards)
    files = {e["costs"] for e in entries} | {
        p for e in entries for p in e["scores"].values()
    }
    leak = [
        leakage_file("probe" if s in PROBE_SCORERS else MODEL, e["env"])
        for e in entries
        for s in e["scores"]
    ]
    return sorted(files) + sorted(set(leak))


def budget_settings(wildcards):
    return {**config["budget"], **config["audits"], "seed": config["seed"]}
