# Shared helpers: config validation at DAG start, the editable-install check, code
# fingerprints and the per-rule settings passed as params.
import re
from pathlib import Path

from snakemake.exceptions import WorkflowError

REPO = Path(workflow.basedir)

try:
    import arcbench
    from arcbench.config import validate as validate_config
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

try:
    validate_config(config, REPO / "workflow" / "schemas" / "config.schema.yaml")
except ConfigError as err:
    raise WorkflowError(str(err))


def fingerprint(script):
    """Code fingerprint of a workflow script (see arcbench.fingerprint)."""
    return code_fingerprint(str(REPO / "workflow" / "scripts" / script))


def checkpoint_entry(wildcards):
    """The config entry of one checkpoint, plus the download settings (both are params)."""
    return {
        **config["checkpoints"][wildcards.name],
        "allow_unpinned": config["allow_unpinned"],
        **config["fetch"],
    }


def all_targets():
    """Every table and figure the workflow defines; stages add theirs as they land."""
    return []
