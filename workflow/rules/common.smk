# Bootstrap and constants: the editable-install check, config validation (before any key is
# read), the names every stage shares, code fingerprints and wildcard constraints. Each stage's
# input helpers live beside its rules; target lists are in targets.smk.
import dataclasses
import hashlib
import json
import re
from argparse import Namespace
from pathlib import Path

from snakemake.exceptions import WorkflowError

REPO = Path(workflow.basedir)

try:
    import arcbench
    from arcbench import layout
    from arcbench.envs.registry import ENV_MODULES, topology_protocol
    from arcbench.infra.config import per_env, swept_epochs
    from arcbench.infra.config import validate as validate_config
    from arcbench.infra.errors import ConfigError
    from arcbench.infra.fingerprint import code_fingerprint
    from arcbench.models.backbones import official_order, swap_arch, swap_backbones
    from arcbench.models.official import (
        OFFICIAL_DIMS,
        official_arch,
        official_data_stats,
    )
    from arcbench.models.plugin_specs import plugin_specs, source_fingerprint
    from arcbench.models.plugin_specs import source_files as plugin_source_files
    from arcbench.planning.params import gap_params, study_params
    from arcbench.pools.candidates import env_settings as pool_env_settings
    from arcbench.pools.candidates import spec_from_config
    from arcbench.report.run_notes import run_note
    from arcbench.report.sections import PAGES
except ImportError as err:
    raise WorkflowError(
        f"the arcbench package is not importable ({err}); run `make venv` and use .venv/bin/snakemake"
    )

if Path(arcbench.__file__).resolve().parent != (REPO / "src" / "arcbench").resolve():
    raise WorkflowError(
        f"arcbench is imported from {Path(arcbench.__file__).parent}, not from this checkout's "
        f"{REPO / 'src' / 'arcbench'}; install it editable: `make venv` (or pip install -e {REPO})"
    )

# The torch rules ask for one GPU each when `device` is cuda (the SLURM executor passes
# --gpus=1; a local run limits them with --resources gpu=N), none on the CPU.
GPUS = 1 if config.get("device") == "cuda" else 0

# Scheduling: the model chains (dataset, encoder, predictor; the end-to-end JEPA's dataset and
# training) are the longest paths of every DAG - the main job's MetaWorld chain is most of its
# wall time - so their jobs start first whenever a core is free, and pools, costs and scores fill
# the other core around them. Priorities order jobs only; no result depends on them.
CHAIN_PRIORITY = 10

# The envs of the encoder-swap and undertraining controls (the paper's Push-T and MetaWorld).
VARIANT_ENVS = ["pusht", "metaworld"]

try:
    validate_config(config, REPO / "workflow" / "schemas" / "config.schema.yaml")
    POOLS = {
        (env, split): spec_from_config(config, env, split)
        for env, splits in config["scales"][config["scale"]]["pools"].items()
        for split in splits
    }
    CADENCE = {env: study_params(config, env, "cadence") for env in VARIANT_ENVS}
    STUDIES = {  # the closed-loop envs' studies, the diagnosed and the gap envs' (they re-plan them)
        env: study_params(config, env)
        for env in {
            *config["closed_loop"]["envs"],
            *config["closed_loop"]["diagnosis_envs"],
            *config["gap"]["envs"],
        }
    }
    # the encoder swap's backbones of the model source: name -> model, label, paper rows
    SWAP = swap_backbones(config)
    # users' world models (arcbench.models.plugins), scored as model `plugin_<name>`
    PLUGINS = {f"plugin_{n}": spec for n, spec in plugin_specs(config, REPO).items()}
    GAP = {  # the closed-loop gap: each planner's episodes per env
        (env, planner): gap_params(config, STUDIES[env], planner)
        for env in config["gap"]["envs"]
        for planner in config["gap"]["planners"]
    }
except ConfigError as err:
    raise WorkflowError(str(err))

P = layout.PATHS  # every results path template (arcbench.layout)
path = layout.path
SCALE = config["scale"]
# The resolved config's SHA-256 (results/summary.md's stamp), without `store` and `job_server`:
# where artifacts are kept and how jobs start are not what they are.
CONFIG_SHA256 = hashlib.sha256(
    json.dumps(
        {k: v for k, v in config.items() if k not in ("store", "job_server")},
        sort_keys=True,
        default=str,
    ).encode()
).hexdigest()
MODEL = "local" if config["models"] == "local" else "official"
# The models the closed-loop studies and the diagnosis run: the configured local families (the
# stand-in `local`, the end-to-end JEPA `lewm`), or the released models.
CLOSED_LOOP_MODELS = (
    config["closed_loop"]["local_families"] if MODEL == "local" else [MODEL]
)
LEWM = "lewm" in CLOSED_LOOP_MODELS
# A relative lock folder is the checkout's (committed locks), whatever the working directory;
# it stays relative when the working directory is the checkout, so that run records (which
# name their inputs) are the same in every clone.
LOCKS = (
    Path(config["locks"])
    if Path(config["locks"]).is_absolute() or REPO.resolve() == Path.cwd().resolve()
    else REPO / config["locks"]
)
# The envs with an official evaluation cost (arcbench.audit.cost_definitions.OFFICIAL_COSTS
# defines one for each env of the release; a test checks they are the same).
OFFICIAL_COST_ENVS = tuple(sorted(OFFICIAL_DIMS))
# The figures, each drawn from the table `layout.table_of` names (arcbench.report.figures.FIGURES;
# not imported here, so that parsing the DAG does not load matplotlib).
FIGURES = (
    "official_audits",
    "topology_stress",
    "cem_budget",
    "replan_k",
    "vjepa_replan_k",
)
# The local encoder-swap variants: only the frozen backbone's pre-training changes.
ENCODER_OBJECTIVES = {"dinov2": "image", "vjepa": "video", "random": "none"}
OFFICIAL_SWAP = official_order(config["official"]["swap"]["backbones"])
# The probe's deployable scorers (score tables under results/scores/{env}/test/probe/).
PROBE_SCORERS = ("probe", "hard_baseline", "context_alignment")
# The topology-stress diagnostics (they read executed terminals by design).
DIAGNOSTIC_SCORERS = ["terminal_euclidean", "terminal_manhattan"]
# the topology stress: each layout under the uniform and the wall-straddling anchor protocol
TOPOLOGY_ENVS = ["umaze", "fourrooms", "umaze_straddle", "fourrooms_straddle"]
# The paper's numbers, transcribed once (a committed file of the checkout).
PAPER_NUMBERS = str(REPO / "workflow" / "data" / "paper_numbers.csv")


def fingerprint(script, *modules):
    """Code fingerprint of a workflow script plus `modules` it reaches only by name, such as the
    simulators of a registry (see arcbench.infra.fingerprint)."""
    return code_fingerprint(str(REPO / "workflow" / "scripts" / script), *modules)


# Model families whose loader `load_world_model` imports by name (FAMILY_LOADERS): part of the
# fingerprint of their own models' jobs only, so an edit to the end-to-end JEPA reruns its chain
# and no stand-in job.
MODEL_MODULES = {
    "lewm": ("arcbench.models.lewm",),
    "proprio_only": ("arcbench.models.proprio_only",),
}


def env_fingerprint(script):
    """Per-env code fingerprint: the script's imports plus the simulator module of {env} (and the
    model family's modules of {model}, where it has some), so an edit to one simulator reruns
    that env's jobs only."""

    def code(wildcards):
        family = MODEL_MODULES.get(getattr(wildcards, "model", None), ())
        return fingerprint(script, ENV_MODULES[wildcards.env], *family)

    return code


def env_settings(wildcards):
    """Simulator settings that change datasets, pools or costs."""
    return pool_env_settings(config, getattr(wildcards, "env", None))


def audit_settings(wildcards):
    return {**config["audits"], "seed": config["seed"]}


def entry_files(entries, keys):
    """The distinct files named under `keys` in a list of per-table entries, sorted."""
    return sorted({entry[key] for entry in entries for key in keys})


wildcard_constraints:
    figure="|".join(FIGURES),
    env="|".join(sorted({env for env, _ in POOLS})),
    split="train|val|test",
    model="|".join(
        ["local", "local_vjepa", "local_random", "local_ep[0-9]+", "lewm", "official"]
        + ["proprio_only"]
        + [f"official_{name}" for name in OFFICIAL_SWAP]
        + list(PLUGINS)
        + ["probe", "diagnostic", "masking", "cadence", "gap"]
    ),
    backbone="|".join(OFFICIAL_SWAP) or "^$",
    planner="|".join(config["gap"]["planners"]),
    variant="dinov2|vjepa|random",
    seed="[0-9]+",
