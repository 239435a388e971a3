# Shared helpers: config validation at DAG start, the editable-install check, code
# fingerprints and the per-rule settings passed as params.
import re
from argparse import Namespace
from pathlib import Path

from snakemake.exceptions import WorkflowError

REPO = Path(workflow.basedir)

try:
    import arcbench
    from arcbench.candidates import env_settings as pool_env_settings
    from arcbench.candidates import spec_from_config
    from arcbench.config import validate as validate_config
    from arcbench.envs.registry import ENV_MODULES
    from arcbench.errors import ConfigError
    from arcbench.fingerprint import code_fingerprint
except ImportError as err:
    raise WorkflowError(
        f"the arcbench package is not importable ({err}); run `make venv` and use .venv/bin/snakemake"
    )

if Path(arcbench.__file__).resolve().parent != (REPO / "src" / "arcbench").resolve():
    raise WorkflowError(
        f"arcbench is imported from {Path(arcbench.__file__).parent}, not from this checkout's "
        f"{REPO / 'src' / 'arcbench'}; install it editable: `make venv` (or pip install -e {REPO})"
    )

SCALE = config["scale"]
# The figures, each named for the table it draws (arcbench.figures.FIGURES; not imported here,
# so that parsing the DAG does not load matplotlib).
FIGURES = ("official_audits", "topology_stress", "cem_budget")
# A relative lock folder is the checkout's (committed locks), whatever the working directory;
# it stays relative when the working directory is the checkout, so that run records (which
# name their inputs) are the same in every clone.
LOCKS = (
    Path(config["locks"])
    if Path(config["locks"]).is_absolute()
    else (
        Path(config["locks"])
        if REPO.resolve() == Path.cwd().resolve()
        else REPO / config["locks"]
    )
)
try:
    validate_config(config, REPO / "workflow" / "schemas" / "config.schema.yaml")
    POOLS = {
        (env, split): spec_from_config(config, env, split)
        for env, splits in config["scales"][config["scale"]]["pools"].items()
        for split in splits
    }
except ConfigError as err:
    raise WorkflowError(str(err))


def fingerprint(script, *modules):
    """Code fingerprint of a workflow script plus `modules` it reaches only by name, such as the
    simulators of a registry (see arcbench.fingerprint)."""
    return code_fingerprint(str(REPO / "workflow" / "scripts" / script), *modules)


def env_fingerprint(script):
    """Per-env code fingerprint: the script's imports plus the simulator module of {env}, so an
    edit to one simulator reruns that env's jobs only."""

    def code(wildcards):
        return fingerprint(script, ENV_MODULES[wildcards.env])

    return code


def checkpoint_entry(wildcards):
    """The config entry of one checkpoint, plus the download settings (both are params)."""
    return {
        **config["checkpoints"][wildcards.name],
        "allow_unpinned": config["allow_unpinned"],
        **config["fetch"],
    }


def pool_spec(wildcards):
    """The pool of one env x split at the configured scale, as plain params."""
    return POOLS[(wildcards.env, wildcards.split)].as_params()


def env_settings(wildcards):
    """Simulator settings that change pools or costs."""
    return pool_env_settings(config)


def useful_tau(wildcards):
    return config["envs"]["useful_tau"][wildcards.env]


def lock_file(wildcards):
    """The committed lock of the test split (a missing one is reported by the job)."""
    if wildcards.split != "test":
        return []
    path = LOCKS / SCALE / f"{wildcards.env}.json"
    return [str(path)] if path.is_file() else []


def lock_settings(wildcards):
    return {"dir": str(LOCKS), "scale": SCALE}


def dataset_spec(wildcards):
    """Size of one env's offline dataset at the configured scale."""
    entry = config["scales"][SCALE]["datasets"][wildcards.env]
    return {"env": wildcards.env, "image_size": config["envs"]["image_size"], **entry}


def dataset_outputs():
    return [
        f"results/datasets/{env}/{name}"
        for env in sorted(config["scales"][SCALE]["datasets"])
        for name in ("data.npz", "stats.json")
    ]


# The encoder-swap variants: only the frozen backbone's pre-training changes.
ENCODER_OBJECTIVES = {"dinov2": "image", "vjepa": "video", "random": "none"}


def encoder_settings(wildcards):
    """Architecture and budget of one local encoder (the image size is the datasets')."""
    lm = config["local_models"]
    return {
        "arch": {**lm["encoder"], "img_size": config["envs"]["image_size"]},
        "objective": ENCODER_OBJECTIVES[wildcards.variant],
        "steps": config["scales"][SCALE]["training"]["encoder_steps"],
        "batch": lm["encoder_batch"],
        "lr": lm["encoder_lr"],
        "seed": config["seed"],
        "device": config["device"],
    }


def predictor_settings(wildcards):
    """Architecture and budget of one local predictor; the undertraining sweep sets its epochs."""
    lm = config["local_models"]
    epochs = getattr(wildcards, "epochs", None)
    return {
        "encoder_arch": {**lm["encoder"], "img_size": config["envs"]["image_size"]},
        "arch": lm["predictor"],
        "epochs": (
            int(epochs)
            if epochs
            else config["scales"][SCALE]["training"]["predictor_epochs"]
        ),
        "batch": lm["predictor_batch"],
        "lr": lm["predictor_lr"],
        "hist": lm["hist"],
        "rollout_steps": lm["rollout_steps"],
        "seed": config["seed"],
        "device": config["device"],
    }


MODEL = "local" if config["models"] == "local" else "official"


def local_model(name):
    """Model name -> (encoder variant, predictor file): `local` is the main local model,
    `local_<variant>` an encoder-swap variant, `local_ep<N>` the undertraining sweep's
    N-epoch predictor on the main encoder."""
    variant, predictor = config["local_models"]["variant"], "predictor.pth"
    suffix = name.removeprefix("local").removeprefix("_")
    if suffix.startswith("ep"):
        predictor = f"predictor_{suffix}.pth"
    elif suffix:
        variant = suffix
    return variant, predictor


def model_files(wildcards):
    """Encoder and predictor of the scored model: trained locally, or the fetched releases."""
    if wildcards.model.startswith("local"):
        variant, predictor = local_model(wildcards.model)
        base = f"results/models/{wildcards.env}/{variant}"
        return {"encoder": f"{base}/encoder.pth", "predictor": f"{base}/{predictor}"}
    official = config["official"]
    return {
        "encoder": f"resources/checkpoints/{official['encoder']['checkpoint']}.pth",
        "predictor": f"resources/checkpoints/{official['envs'][wildcards.env]['checkpoint']}.pth",
    }


def score_settings(wildcards):
    """How a pool is scored; for official models also the released dims and DATA_STATS."""
    settings = {
        "device": config["device"],
        "batch": config["scoring"]["batch"],
        "source": (
            "trained locally in this DAG"
            if wildcards.model.startswith("local")
            else "official release"
        ),
        "official": {
            "alpha": config["scoring"]["alpha"],
            "ctxt_window": config["scoring"]["ctxt_window"],
        },
    }
    if wildcards.model == "official":
        official = config["official"]
        entry = official["envs"][wildcards.env]
        env_dims = {
            "pusht": (2, 4),
            "metaworld": (4, 4),
            "pointmaze": (2, 4),
            "wall": (2, 2),
        }
        action_dim, proprio_dim = env_dims[wildcards.env]
        tile = lambda v: (
            None if v is None else list(v) * 5
        )  # noqa: E731  one model action = 5 env actions
        stats = entry["data_stats"]
        encoder = {k: v for k, v in official["encoder"].items() if k != "checkpoint"}
        grid = official["image_size"] // encoder["patch_size"]
        settings["official"]["arch"] = {
            "encoder": encoder,
            "predictor": {
                **official["predictor"],
                "enc_dim": encoder["embed_dim"],
                "action_dim": 5 * action_dim,
                "proprio_dim": proprio_dim,
                "grid": [grid, grid],
            },
            "image_size": official["image_size"],
        }
        settings["official"]["data_stats"] = {
            "action_mean": tile(stats["action_mean"]),
            "action_std": tile(stats["action_std"]),
            "proprio_mean": stats["proprio_mean"],
            "proprio_std": stats["proprio_std"],
            "frameskip": 5,
        }
    return settings


def score_outputs(models=None, envs=None):
    """Every score table of the given models (default: the configured model source)."""
    sc = config["scoring"]
    return [
        f"results/scores/{env}/{split}/{model}/{scorer}.parquet"
        for model in (models or [MODEL])
        for env in (envs or sc["envs"])
        for split in sc["splits"]
        for scorer in sc["scorers"]
    ]


# The envs of the encoder-swap and undertraining controls (the paper's Push-T and MetaWorld).
VARIANT_ENVS = ["pusht", "metaworld"]


def variant_outputs():
    """Encoder-swap and undertraining scores (local models only; not part of the main job)."""
    if MODEL != "local":
        return []
    swap = [
        f"local_{v}"
        for v in ENCODER_OBJECTIVES
        if v != config["local_models"]["variant"]
    ]
    sweep = [
        f"local_ep{e}"
        for e in config["scales"][SCALE]["training"]["undertraining_epochs"]
    ]
    return score_outputs(swap + sweep, envs=VARIANT_ENVS)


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
                    "scores": f"results/scores/{env}/{split}/{MODEL}/official_l2.parquet",
                    "anchors": f"results/candidates/{env}/{split}/anchors.parquet",
                    "candidates": f"results/candidates/{env}/{split}/candidates.parquet",
                    **model_files(w),
                    "settings": score_settings(w),
                }
            )
    return entries


def leakage_file(model, env):
    """The leakage audit of the score job of `model` on `env`'s pools; a table that reads
    those score tables depends on it."""
    return f"results/audits/leakage/{model}/{env}.json"


def leakage_inputs(wildcards):
    """The audited artifacts: one model x env's score tables (for `probe`: everything the
    probe's jobs wrote), or every one in the DAG."""
    if not hasattr(wildcards, "model"):
        return (
            score_outputs()
            + variant_outputs()
            + [f for env in config["probe"]["envs"] for f in probe_outputs(env)]
            + [
                f"results/scores/{env}/test/diagnostic/{s}.parquet"
                for env in TOPOLOGY_ENVS
                for s in DIAGNOSTIC_SCORERS
            ]
        )
    if wildcards.model == "probe":
        return probe_outputs(wildcards.env)
    if wildcards.model == "diagnostic":
        return [
            f"results/scores/{wildcards.env}/test/diagnostic/{s}.parquet"
            for s in DIAGNOSTIC_SCORERS
        ]
    return score_outputs([wildcards.model], envs=[wildcards.env])


# The probe's deployable scorers (score tables under results/scores/{env}/test/probe/).
PROBE_SCORERS = ("probe", "hard_baseline", "context_alignment")


def probe_outputs(env):
    """Every file the probe's jobs write for one env."""
    base = f"results/probe/{env}"
    return (
        [f"{base}/{split}/latent_features.npz" for split in ("train", "val", "test")]
        + [f"{base}/selection.json", f"{base}/test/alternatives.parquet"]
        + [f"{base}/test/predicted_terminals.parquet"]
        + [f"results/scores/{env}/test/probe/{name}.parquet" for name in PROBE_SCORERS]
    )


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
            pool = f"results/candidates/{wildcards.env}/{split}"
            out[f"{split}_anchors"] = f"{pool}/anchors.parquet"
            out[f"{split}_candidates"] = f"{pool}/candidates.parquet"
            out[f"{split}_latent"] = (
                f"results/probe/{wildcards.env}/{split}/latent_features.npz"
            )
            if costs:
                out[f"{split}_costs"] = f"{pool}/costs.parquet"
        return out

    return files


def probe_settings(wildcards):
    """The probe grid and this env's hard-baseline grid."""
    return {
        "grid": config["probe"]["grid"],
        "hard": config["probe"]["hard"][wildcards.env],
    }


def entry_files(entries, keys):
    """The distinct files named under `keys` in a list of per-table entries, sorted."""
    return sorted({entry[key] for entry in entries for key in keys})


def reproducibility_inputs(wildcards):
    keys = ("scores", "anchors", "candidates", "encoder", "predictor")
    return entry_files(reproducibility_tables(wildcards), keys)


def undertraining_entries(wildcards):
    """The main predictor and every sweep predictor of Push-T and MetaWorld, on the test split."""
    training = config["scales"][SCALE]["training"]
    sweep = [(training["predictor_epochs"], "local")]
    sweep += [(e, f"local_ep{e}") for e in training["undertraining_epochs"]]
    return [
        {
            "env": env,
            "epochs": epochs,
            "model": model,
            "scores": f"results/scores/{env}/test/{model}/official_l2.parquet",
            "costs": f"results/candidates/{env}/test/costs.parquet",
        }
        for env in VARIANT_ENVS
        for epochs, model in sweep
    ]


def undertraining_inputs(wildcards):
    entries = undertraining_entries(wildcards)
    return entry_files(entries, ("scores", "costs")) + leakage_files(entries)


def pool_entries(envs, models, scorer="official_l2"):
    """The test-split score table of each env x model with the pool files it is audited on."""
    return [
        {
            "env": env,
            "model": model,
            "scores": f"results/scores/{env}/test/{model}/{scorer}.parquet",
            "costs": f"results/candidates/{env}/test/costs.parquet",
            "anchors": f"results/candidates/{env}/test/anchors.parquet",
            "candidates": f"results/candidates/{env}/test/candidates.parquet",
        }
        for env in envs
        for model in models
    ]


def audited_files(entries):
    """A table's inputs: its entries' files plus the leakage audit of each model it reads."""
    keys = ("scores", "costs", "anchors", "candidates")
    return entry_files(entries, keys) + leakage_files(entries)


def leakage_files(entries):
    """The leakage audits of the score tables named in a table's entries."""
    pairs = sorted({(entry["model"], entry["env"]) for entry in entries})
    return [leakage_file(model, env) for model, env in pairs]


def official_audits_entries(wildcards):
    """Push-T and MetaWorld test pools scored by the configured model with the official L2."""
    return pool_entries(("pusht", "metaworld"), [MODEL])


def official_audits_inputs(wildcards):
    return audited_files(official_audits_entries(wildcards))


def maze_mirage_entries(wildcards):
    """PointMaze and Wall test pools scored by the configured model with the official L2."""
    return pool_entries(("pointmaze", "wall"), [MODEL])


def maze_mirage_inputs(wildcards):
    return audited_files(maze_mirage_entries(wildcards))


BACKBONES = {
    "dinov2": "DINOv2-role image encoder (local)",
    "vjepa": "V-JEPA-role video encoder (local)",
    "random": "random-init frozen control (local)",
}


def backbone_model(variant):
    """The model name of a local encoder-swap variant (the main variant is `local`)."""
    return (
        "local" if variant == config["local_models"]["variant"] else f"local_{variant}"
    )


def encoder_swap_entries(wildcards):
    """Push-T and MetaWorld test pools scored by every local backbone variant."""
    return [
        {**entry, "backbone": variant, "label": BACKBONES[variant]}
        for variant in ENCODER_OBJECTIVES
        for entry in pool_entries(VARIANT_ENVS, [backbone_model(variant)])
    ]


def encoder_swap_inputs(wildcards):
    return audited_files(encoder_swap_entries(wildcards))


def examples_entries(wildcards):
    """The test pools of Push-T and MetaWorld scored by the examples' backbone variant."""
    return pool_entries(VARIANT_ENVS, [backbone_model(config["examples"]["variant"])])


def examples_inputs(wildcards):
    return audited_files(examples_entries(wildcards))


def examples_settings(wildcards):
    ex = config["examples"]
    return {
        "frames": ex["frames"],
        "size": ex["size"],
        "label": f"{BACKBONES[ex['variant']]} + official_l2",
        "env_settings": pool_env_settings(config),
    }


# The paper's numbers, transcribed once (a committed file of the checkout).
PAPER_NUMBERS = str(REPO / "workflow" / "data" / "paper_numbers.csv")


def comparison_tables(wildcards=None):
    """Our tables that the paper comparison reads, by the name the paper data file uses."""
    names = ["official_audits", "maze_mirage", "repair", "topology_stress"]
    if MODEL == "local":
        names.append("vjepa_encoder_swap")
    return {name: f"results/tables/{name}.csv" for name in names}


# The topology-stress diagnostics (they read executed terminals by design).
DIAGNOSTIC_SCORERS = ["terminal_euclidean", "terminal_manhattan"]
TOPOLOGY_ENVS = ["umaze", "fourrooms"]


def topology_entries(wildcards):
    return [
        {
            "env": env,
            "scorer": scorer,
            "scores": f"results/scores/{env}/test/diagnostic/{scorer}.parquet",
            "costs": f"results/candidates/{env}/test/costs.parquet",
            "anchors": f"results/candidates/{env}/test/anchors.parquet",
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
    entries = []
    for env in config["probe"]["envs"]:
        entry = {
            "env": env,
            "costs": f"results/candidates/{env}/test/costs.parquet",
            "terminals": f"results/probe/{env}/test/predicted_terminals.parquet",
            "latent": f"results/scores/{env}/test/{MODEL}/official_l2.parquet",
        }
        entry |= {
            n: f"results/scores/{env}/test/probe/{n}.parquet" for n in PROBE_SCORERS
        }
        entries.append(entry)
    return entries


def repair_inputs(wildcards):
    keys = ("costs", "terminals", "latent", *PROBE_SCORERS)
    envs = config["probe"]["envs"]
    return entry_files(repair_entries(wildcards), keys) + [
        leakage_file(model, env) for env in envs for model in ("probe", MODEL)
    ]


def selection_audit_entries(wildcards):
    return [
        {
            "env": env,
            "selection": f"results/probe/{env}/selection.json",
            "alternatives": f"results/probe/{env}/test/alternatives.parquet",
            "costs": f"results/candidates/{env}/test/costs.parquet",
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
        stored = {
            n: f"results/scores/{env}/test/probe/{n}.parquet" for n in PROBE_SCORERS
        }
        entries.append({"env": env, **files, **stored})
    return entries


def probe_rerun_inputs(wildcards):
    entries = probe_rerun_entries(wildcards)
    return sorted({v for e in entries for k, v in e.items() if k != "env"})


def budget_entries(wildcards):
    """Per budget domain: test costs and the cached test score table of each audited scorer."""
    where = {name: "probe" for name in PROBE_SCORERS}
    return [
        {
            "env": env,
            "costs": f"results/candidates/{env}/test/costs.parquet",
            "scores": {
                s: f"results/scores/{env}/test/{where.get(s, MODEL)}/{s}.parquet"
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


def audit_settings(wildcards):
    return {**config["audits"], "seed": config["seed"]}


def pool_outputs():
    """Every pool and its costs at the configured scale."""
    return [
        f"results/candidates/{env}/{split}/{name}.parquet"
        for env, split in sorted(POOLS)
        for name in ("anchors", "candidates", "costs")
    ]


def all_targets():
    """Every table and figure the workflow defines; stages add theirs as they land."""
    return (
        dataset_outputs()
        + pool_outputs()
        + score_outputs()
        + variant_outputs()
        + ["results/audits/reproducibility.json", "results/audits/leakage.json"]
        + (["results/tables/undertraining.csv"] if MODEL == "local" else [])
        + ["results/tables/official_audits.csv", "results/tables/maze_mirage.csv"]
        + (
            [
                "results/tables/vjepa_encoder_swap.csv",
                "results/tables/family_decomposition.csv",
            ]
            if MODEL == "local"
            else []
        )
        + ["results/tables/repair.csv", "results/audits/selection.json"]
        + ["results/audits/reruns.json", "results/tables/topology_stress.csv"]
        + ["results/tables/cem_budget.csv"]
        + ["results/tables/paper_comparison.csv"]
        + [
            f"results/figures/{name}.{ext}"
            for name in FIGURES
            for ext in ("pdf", "png")
        ]
        + (
            [f"results/figures/vjepa_mirage_examples.{ext}" for ext in ("pdf", "png")]
            if MODEL == "local"
            else []
        )
    )


wildcard_constraints:
    figure="|".join(FIGURES),
    env="|".join(sorted({env for env, _ in POOLS})),
    split="train|val|test",
    model="local|local_vjepa|local_random|local_ep[0-9]+|official|probe|diagnostic",
    variant="dinov2|vjepa|random",
