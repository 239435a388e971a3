"""Lineage walks over run records: from any artifact back to its sources, as a tree, text and
Graphviz; foreign or edited files are not artifacts."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from arcbench.infra.errors import NotAnArtifact
from arcbench.infra.job import Job
from arcbench.infra.lineage import format_dot, format_tree, lineage
from arcbench.infra.store import Store, sha256_file


def test_lineage_walks_back_to_sources(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    store = Store(tmp_path / "store")
    Path("config.txt").write_text("cfg")
    first = Job("make_a", {"env": "wall"}, ["config.txt"], ["a.bin"], {"code": "c1"}, 1, store)
    first.sources.append({"url": "file:///upstream.pth", "sha256": "f" * 64})
    first.write_bytes("a.bin", b"A")
    first.finish()
    second = Job(
        "make_b", {"env": "wall"}, ["a.bin", "config.txt"], ["b.bin"], {"code": "c2"}, 1, store
    )
    second.write_bytes("b.bin", b"B")
    second.finish()

    tree = lineage(store, "b.bin")
    assert tree["job"]["rule"] == "make_b"
    a_node, cfg_node = tree["job"]["inputs"]
    assert a_node["job"]["rule"] == "make_a" and a_node["sha256"] == sha256_file("a.bin")
    assert a_node["job"]["sources"][0]["url"] == "file:///upstream.pth"
    assert cfg_node["job"] is None
    json.dumps(tree)  # serialisable
    text = format_tree(tree)
    assert (
        "make_b" in text
        and "make_a" in text
        and "(source file)" in text
        and "file:///upstream.pth" in text
    )
    dot = format_dot(tree)
    assert dot.startswith("digraph") and "make_a" in dot and dot.count("->") >= 4


def test_lineage_of_a_foreign_or_edited_file_is_not_an_artifact(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    store = Store(tmp_path / "store")
    j = Job("make_a", {}, [], ["a.bin"], {}, 1, store)
    j.write_bytes("a.bin", b"A")
    j.finish()
    Path("a.bin").write_bytes(b"edited by hand")
    with pytest.raises(NotAnArtifact, match="not a workflow artifact"):
        lineage(store, "a.bin")
    with pytest.raises(NotAnArtifact, match="no such file"):
        lineage(store, "missing.bin")
