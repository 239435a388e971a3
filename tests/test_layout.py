"""The results layout: every template has a known role, paths fill in, roles read back."""

from __future__ import annotations

import re

import pytest

from arcbench import layout

ROLES = {"checkpoint", "dataset", "anchors", "candidates", "costs", "model", "scores"}
ROLES |= {"probe", "episodes", "audit", "table", "figure", "report"}


def test_every_template_has_a_known_role_and_reads_back() -> None:
    for name, (role, template) in layout.TEMPLATES.items():
        assert role in ROLES, name
        wildcards = {w: f"w{i}" for i, w in enumerate(re.findall(r"\{(\w+)\}", template))}
        found = layout.role_of(layout.path(name, **wildcards))
        assert (found.kind, found.artifact) == (role, name)
        assert found.env == wildcards.get("env")


def test_costs_role_carries_env_and_split_under_any_prefix() -> None:
    role = layout.role_of("/work/x/results/candidates/pusht/val/costs.parquet")
    assert role.as_dict() == {"role": "costs", "env": "pusht", "split": "val"}
    assert layout.role_of("results/probe/wall/test/alternatives.parquet").split == "test"
    assert layout.role_of("results/candidates/pusht/val/costs.csv").kind == "other"
    assert layout.role_of("notes/costs.parquet").kind == "other"


def test_path_needs_every_wildcard_and_moves_under_another_results_folder() -> None:
    assert (
        layout.path("costs", env="wall", split="test")
        == "results/candidates/wall/test/costs.parquet"
    )
    assert layout.path("costs", "/data/r", env="wall", split="test") == (
        "/data/r/candidates/wall/test/costs.parquet"
    )
    with pytest.raises(KeyError, match="needs split"):
        layout.path("costs", env="wall")


def test_rule_templates_are_the_layouts() -> None:
    """`PATHS` is what the rules name their outputs with: the same strings as `TEMPLATES`."""
    assert {k: getattr(layout.PATHS, k) for k in layout.TEMPLATES} == {
        k: t for k, (_, t) in layout.TEMPLATES.items()
    }


@pytest.mark.smoke
def test_every_file_a_build_writes_has_a_known_role(smoke) -> None:
    """Every output of every rule (the whole smoke DAG) is in the layout, so the leakage audit
    knows what each file a job opens is."""
    files = [
        p.relative_to(smoke.workdir).as_posix()
        for top in ("results", "resources")
        for p in (smoke.workdir / top).rglob("*")
        if p.is_file()
    ]
    assert len(files) > 100
    unknown = [f for f in files if layout.role_of(f).kind == "other"]
    assert unknown == []
