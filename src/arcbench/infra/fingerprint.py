"""Code fingerprints: a rule reruns when, and only when, code that can change its outputs changed.

Snakemake tracks a `script:` file by mtime and does not see the modules it imports at all. The
fingerprint hashes the script plus the source of every `arcbench` module it imports, transitively
(found by parsing `import` statements, so nothing is executed), and is passed to every rule as
`params: code=...`; Snakemake's params trigger then reruns exactly the affected jobs.

Excluded, by a package rule rather than a hand-kept list, because they cannot change any
result's bytes (a change there must not rerun the workflow):

- every module of `arcbench.infra` - where bytes are kept, how files are replaced, what is
  recorded about a job, how downloads are verified (their output is pinned by SHA-256), how the
  files a job opens are traced, exception types, config validation, this module;
- `arcbench.cli` - the command-line front end.

The walk does not follow imports made by these modules either: what they use serves the record
keeping (e.g. `arcbench.layout` for the trace), not the job's computation. A module that can
change an artifact's bytes therefore never belongs in `arcbench.infra` (`arcbench.runtime`,
the thread and seed settings, lives beside it for that reason).
"""

from __future__ import annotations

import ast
import hashlib
import os
from functools import cache
from pathlib import Path

PACKAGE = "arcbench"
PACKAGE_DIR = Path(__file__).resolve().parents[1]
FRONT_ENDS = frozenset({"arcbench.cli"})


def is_infrastructure(name: str) -> bool:
    """The package rule: `arcbench.infra` and its modules, and the front ends."""
    return name == "arcbench.infra" or name.startswith("arcbench.infra.") or name in FRONT_ENDS


@cache
def module_file(name: str) -> Path | None:
    """Source file of an `arcbench` module or package, or None if there is no such module.

    Cached, like `_imported_modules`: one Snakemake process asks for the same modules once per
    rule script, and the files do not change while it builds its DAG."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = PACKAGE_DIR.joinpath(*parts[1:])
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    return None


@cache
def _imported_modules(source: Path, module: str | None) -> frozenset[str]:
    """`arcbench` modules imported by one file (including parent packages that import runs).

    Cached: every rule script's closure walks most of the package, and parsing each module once
    per Snakemake process instead of once per script halves a dry run of the DAG."""
    tree = ast.parse(source.read_text(), filename=str(source))
    package = (
        module if source.name == "__init__.py" else (module.rpartition(".")[0] if module else None)
    )
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level and package:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - node.level + 1]
                base = ".".join([*anchor, node.module] if node.module else anchor)
            else:
                base = node.module or ""
            # `from arcbench.x import y`: y may be a submodule or an attribute.
            names = [base] + [f"{base}.{alias.name}" for alias in node.names]
        else:
            continue
        for name in names:
            parts = name.split(".")
            for i in range(1, len(parts) + 1):  # importing a.b.c runs a and a.b as well
                candidate = ".".join(parts[:i])
                if module_file(candidate) is not None:
                    found.add(candidate)
    return frozenset(found)


def imported_closure(script: str | os.PathLike[str], *extra_modules: str) -> list[str]:
    """Every `arcbench` module the script (and `extra_modules`) import, transitively, sorted.

    `extra_modules` are modules a job loads by name at run time (its env's simulator, through
    `arcbench.envs.registry`), which no import statement shows.
    """
    seen: set[str] = set()
    todo = sorted(_imported_modules(Path(script), None) | set(extra_modules))
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        path = module_file(name)
        if path is not None and not is_infrastructure(name):
            todo.extend(sorted(_imported_modules(path, name) - seen))
    return sorted(seen)


@cache
def code_fingerprint(script: str, *extra_modules: str) -> str:
    """SHA-256 over the script and the result-affecting modules it (and `extra_modules`) import,
    transitively; see the module docstring for what is excluded."""
    digest = hashlib.sha256()
    digest.update(b"script\0" + Path(script).read_bytes())
    for name in imported_closure(script, *extra_modules):
        if is_infrastructure(name):
            continue
        path = module_file(name)
        assert path is not None
        digest.update(f"\0module {name}\0".encode() + path.read_bytes())
    return digest.hexdigest()
