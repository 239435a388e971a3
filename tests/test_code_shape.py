"""The code stays readable in pieces: no module over 400 lines, no function over 60, and every
workflow script thin (its logic belongs in the package, where it is unit-tested)."""

from __future__ import annotations

import ast
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SOURCES = [*sorted((REPO / "src").rglob("*.py")), *sorted((REPO / "bench").glob("*.py"))]
SCRIPTS = sorted((REPO / "workflow" / "scripts").glob("*.py"))


def test_no_long_modules_or_functions() -> None:
    long = []
    for path in SOURCES + SCRIPTS:
        text = path.read_text()
        if len(text.splitlines()) > 400:
            long.append(f"{path.relative_to(REPO)}: {len(text.splitlines())} lines")
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                size = node.end_lineno - node.lineno + 1
                if size > 60:
                    long.append(f"{path.relative_to(REPO)}:{node.lineno} {node.name}: {size}")
    assert long == []


def test_workflow_scripts_are_thin() -> None:
    fat = {p.name: n for p in SCRIPTS if (n := len(p.read_text().splitlines())) > 45}
    assert fat == {}


def test_common_smk_is_bootstrap_only() -> None:
    assert len((REPO / "workflow" / "rules" / "common.smk").read_text().splitlines()) < 200
