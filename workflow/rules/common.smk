# Shared helpers: config validation at DAG start, the editable-install check, code
# fingerprints and the per-rule settings passed as params.
import re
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
# A relative lock folder is the checkout's (committed locks), whatever the working directory.
LOCKS = (
    Path(config["locks"])
    if Path(config["locks"]).is_absolute()
    else REPO / config["locks"]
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


def fingerprint(script):
    """Code fingerprint of a workflow script (see arcbench.fingerprint)."""
    return code_fingerprint(str(REPO / "workflow" / "scripts" / script))


def env_fingerprint(script):
    """Per-env code fingerprint: the script's imports plus the simulator module of {env}, so an
    edit to one simulator reruns that env's jobs only."""

    def code(wildcards):
        return code_fingerprint(
            str(REPO / "workflow" / "scripts" / script), ENV_MODULES[wildcards.env]
        )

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


def pool_outputs():
    """Every pool and its costs at the configured scale."""
    return [
        f"results/candidates/{env}/{split}/{name}.parquet"
        for env, split in sorted(POOLS)
        for name in ("anchors", "candidates", "costs")
    ]


def all_targets():
    """Every table and figure the workflow defines; stages add theirs as they land."""
    return dataset_outputs() + pool_outputs()


wildcard_constraints:
    env="|".join(sorted({env for env, _ in POOLS})),
    split="train|val|test",
