"""How `arcbench` commands find their config and store, the way the workflow does: `--config`
(default ./config.yaml) with `--configfile` overlays merged over it in order (as
`snakemake --configfile`), `store:` from the result unless `--store` or ARCBENCH_STORE says
otherwise, and `--store` accepted after a command's name as well as before it. Users keep their
store and settings in an overlay; a command that ignored it would read another store."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import yaml

from arcbench.infra.config import deep_merge
from arcbench.infra.errors import ArcbenchError
from arcbench.infra.store import Store, resolve_root


def resolved_config(args: argparse.Namespace) -> dict[str, Any]:
    """The config as the workflow resolves it: `--config` (default ./config.yaml; may be absent
    then) with each `--configfile` overlay merged over it in order, as Snakemake merges them."""
    config: dict[str, Any] = {}
    base = getattr(args, "config", "config.yaml")
    explicit = base != "config.yaml"
    for path in [base, *getattr(args, "configfile", [])]:
        if not Path(path).is_file():
            if path == base and not explicit:
                continue
            raise ArcbenchError(f"{path}: no such config file")
        loaded = yaml.safe_load(Path(path).read_text()) or {}
        if not isinstance(loaded, dict):
            raise ArcbenchError(f"{path}: expected a YAML mapping of config keys, got {loaded!r}")
        config = deep_merge(config, loaded)
    return config


def resolved_store(args: argparse.Namespace) -> Store:
    """--store (before or after the subcommand), else ARCBENCH_STORE, else `store:` of the
    config with its overlays (as the workflow resolves it), else the default root."""
    if getattr(args, "store", None) is not None:
        return Store(args.store)
    return Store(resolve_root(resolved_config(args).get("store")))


def checked_env(env: str, known: list[str], args: argparse.Namespace, what: str) -> str:
    """`--env` must be one the config has (for `what`); the error lists them."""
    if env not in known:
        sources = " + ".join([getattr(args, "config", "config.yaml"), *args.configfile])
        raise ArcbenchError(f"--env '{env}': expected one of {sorted(known)} ({what} in {sources})")
    return env


def common_options(
    parser: argparse.ArgumentParser, what: str = "for `store:`"
) -> argparse.ArgumentParser:
    """The options every command that resolves the store or reads config takes, after its name
    as well as before: `--store`, `--config` and repeatable `--configfile` overlays."""
    parser.add_argument(
        "--store", default=argparse.SUPPRESS, help="store root (overrides the config's `store:`)"
    )
    parser.add_argument("--config", default="config.yaml", help=f"the workflow config ({what})")
    parser.add_argument(
        "--configfile",
        action="append",
        default=[],
        help="an overlay merged over --config, in order, as snakemake --configfile (repeatable)",
    )
    return parser
