"""Run records, the output index, lineage walks and the job context used by rule scripts."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import pytest

from arcbench.infra.errors import ArcbenchError, NotAnArtifact
from arcbench.infra.job import Job, job
from arcbench.infra.lineage import format_dot, format_tree, lineage
from arcbench.infra.records import Records
from arcbench.infra.store import Store, sha256_file


class _Named(list):
    """The shape of Snakemake's Namedlist: a list that also has .items()."""

    def __init__(self, **named: object) -> None:
        super().__init__(named.values())
        self._named = named

    def items(self):
        return self._named.items()


def _smk(tmp_path: Path, fail: bool = False) -> SimpleNamespace:
    return SimpleNamespace(
        rule="demo",
        wildcards=_Named(env="wall"),
        input=["in.txt"],
        output=["results/out.bin"],
        params=_Named(code="abc", n=3),
        threads=1,
        log=["logs/demo.log"],
        config={"store": str(tmp_path / "store")},
    )


def test_job_context_records_everything(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("in.txt").write_text("input")
    with job(_smk(tmp_path)) as j:
        print("hello from the job")
        j.write_bytes("results/out.bin", b"output")
    assert "hello from the job" in Path("logs/demo.log").read_text()
    store = Store(tmp_path / "store")
    [(rec_sha, record)] = Records(store).producers(sha256_file("results/out.bin"))
    assert record["rule"] == "demo" and record["wildcards"] == {"env": "wall"}
    assert record["params"] == {"code": "abc", "n": 3} and record["code"] == "abc"
    assert record["inputs"] == [{"path": "in.txt", "sha256": sha256_file("in.txt"), "size": 5}]
    assert record["outputs"][0]["sha256"] == sha256_file("results/out.bin")
    assert record["threads"] == 1 and record["packages"]["numpy"]
    for key in ("git", "python", "environment_lock_sha256", "platform", "start", "end"):
        assert key in record
    assert store.has(record["outputs"][0]["sha256"])
    assert dict(Records(store).latest()) == {rec_sha: record}


def test_failed_job_leaves_no_output_and_no_record(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("in.txt").write_text("input")
    with pytest.raises(RuntimeError), job(_smk(tmp_path)) as j:
        j.write_bytes("results/out.bin", b"partial work")
        raise RuntimeError("boom")
    assert not Path("results/out.bin").exists()
    assert list(Records(Store(tmp_path / "store")).latest()) == []
    assert "RuntimeError: boom" in Path("logs/demo.log").read_text()


def test_undeclared_or_missing_outputs_are_errors(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    j = Job("demo", {}, [], ["results/a"], {}, 1, Store(tmp_path / "store"))
    with pytest.raises(ArcbenchError, match="not a declared output"):
        j.write_bytes("results/other", b"x")
    with pytest.raises(ArcbenchError, match="declared output results/a was not written"):
        j.finish()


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
