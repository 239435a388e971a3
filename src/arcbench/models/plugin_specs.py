"""Plug-in entries of the config (`plugins:`), read while the DAG is built: which plug-ins,
their kind, factory, arguments and input files, and their source fingerprint.

Pure Python, importing nothing of the plug-in (the score rule imports it, in its job; see
`arcbench.models.plugins` for the protocol).
"""

from __future__ import annotations

import hashlib
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from arcbench.infra.errors import ConfigError
from arcbench.infra.fingerprint import code_fingerprint

KINDS = ("latent", "scorer")
RESERVED_INPUTS = ("anchors", "candidates")  # the score rule's own inputs


@dataclass(frozen=True)
class PluginSpec:
    name: str
    kind: str  # latent | scorer
    factory: str  # "package.module:callable"
    path: str | None = None
    args: dict[str, Any] = field(default_factory=dict)
    inputs: dict[str, str] = field(default_factory=dict)
    closed_loop: bool = False  # a latent plug-in the planner drives (masking rows)

    @property
    def module(self) -> str:
        return self.factory.partition(":")[0]


def plugin_specs(config: dict[str, Any], root: Path) -> dict[str, PluginSpec]:
    """The configured plug-ins, with `path` resolved against `root` (the checkout); a factory
    that is not `module:callable` is a ConfigError naming the plug-in."""
    specs = {}
    for name, entry in (config.get("plugins") or {}).items():
        module, _, attr = entry["factory"].partition(":")
        if not module or not attr:
            raise ConfigError(
                f"config: plugins.{name}.factory is '{entry['factory']}', expected 'module:callable'"
            )
        clash = sorted(set(entry.get("inputs") or {}) & set(RESERVED_INPUTS))
        if clash:
            raise ConfigError(f"config: plugins.{name}.inputs may not be named {clash}")
        where = entry.get("path")
        specs[name] = PluginSpec(
            name,
            entry.get("kind", "latent"),
            entry["factory"],
            str(root / where) if where and not Path(where).is_absolute() else where,
            dict(entry.get("args") or {}),
            dict(entry.get("inputs") or {}),
            bool(entry.get("closed_loop", False)),
        )
        if specs[name].closed_loop and specs[name].kind != "latent":
            raise ConfigError(f"config: plugins.{name}.closed_loop needs kind latent (a planner)")
    return specs


def source_files(spec: PluginSpec) -> list[Path]:
    """The plug-in's source: its module file, or every `.py` of its package, found on its
    `path` or sys.path without importing it (the DAG is built before any job runs)."""
    parts = spec.module.split(".")
    roots = ([spec.path] if spec.path else []) + [p or "." for p in sys.path]
    for root in roots:
        base = Path(root).joinpath(*parts)
        if (base / "__init__.py").is_file():
            return sorted(base.rglob("*.py"))
        if base.with_suffix(".py").is_file():
            return [base.with_suffix(".py")]
    raise ConfigError(
        f"plug-in '{spec.name}': module {spec.module} not found on {roots[:3]}... "
        f"(plugins.{spec.name}.factory / .path)"
    )


def source_fingerprint(spec: PluginSpec) -> str:
    """SHA-256 over the factory string, each source file's bytes and its code fingerprint (the
    `arcbench` modules it imports, as the workflow's own scripts are fingerprinted)."""
    digest = hashlib.sha256(spec.factory.encode())
    for file in source_files(spec):
        digest.update(file.name.encode() + b"\0" + file.read_bytes())
        digest.update(code_fingerprint(str(file)).encode())
    return digest.hexdigest()
