"""`arcbench audit`: a user's score table against a stored pool, and its input errors; the
config overlays and store resolution every command shares."""

from __future__ import annotations

import re
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import yaml

from arcbench.cli import main
from arcbench.formats import tables
from arcbench.infra.records import Records
from arcbench.infra.store import Store


def _stored_pool(results: Path) -> None:
    """A 2-anchor x 3-candidate Wall test pool, as the workflow stores it."""
    pool = results / "candidates" / "wall" / "test"
    pool.mkdir(parents=True)
    anchors = {"env": ["wall"] * 2, "split": ["test"] * 2, "seed": [0, 0], "anchor_id": [0, 1],
               "start": [[0.0, 0.0]] * 2, "goal": [[1.0, 1.0]] * 2}  # fmt: skip
    costs = {"anchor_id": [0, 0, 0, 1, 1, 1], "cand_id": [0, 1, 2] * 2,
             "terminal": [[0.0, 0.0]] * 6, "true_cost": [0.0, 1.0, 2.0, 2.0, 1.0, 0.0],
             "success": [False] * 6, "useful": [True] * 6}  # fmt: skip
    (pool / "anchors.parquet").write_bytes(tables.to_bytes("anchors", anchors))
    (pool / "costs.parquet").write_bytes(tables.to_bytes("costs", costs))


def _scores(path: Path, anchor_ids: list[int], cand_ids: list[int], score: list[float]) -> str:
    pq.write_table(pa.table({"anchor_id": anchor_ids, "cand_id": cand_ids, "score": score}), path)
    return str(path)


def test_audit_prints_and_writes_the_metrics(tmp_path: Path, capsys) -> None:
    _stored_pool(tmp_path / "results")
    # anchor 0 ranked perfectly, anchor 1 inverted (regret 2)
    scores = _scores(
        tmp_path / "mine.parquet", [0, 0, 0, 1, 1, 1], [0, 1, 2] * 2, [1.0, 2.0, 3.0] * 2
    )
    out = tmp_path / "mine.csv"
    args = ["audit", "--scores", scores, "--env", "wall", "--results", str(tmp_path / "results")]
    assert main([*args, "--out", str(out), "--resamples", "200"]) == 0
    printed = capsys.readouterr().out
    assert "mean_top1_regret       1.0000" in printed and "hit@1                  0.5000" in printed
    row = out.read_text().splitlines()
    header, values = row[0].split(","), row[1].split(",")
    assert dict(zip(header, values, strict=True))["wrong_rate"] == "0.5"


@pytest.mark.parametrize(
    ("anchor_ids", "cand_ids", "message"),
    [
        ([0, 0, 0, 7], [0, 1, 2, 0], r"anchor_id \[7\] not in the pool"),
        ([0, 0], [0, 1], "anchor 0 has no score for cand_id 2"),
        ([0, 0, 0, 0], [0, 1, 2, 2], "scored more than once"),
    ],
)
def test_audit_input_errors_name_the_problem(
    tmp_path: Path, capsys, anchor_ids: list[int], cand_ids: list[int], message: str
) -> None:
    _stored_pool(tmp_path / "results")
    scores = _scores(tmp_path / "s.parquet", anchor_ids, cand_ids, [0.0] * len(anchor_ids))
    args = ["audit", "--scores", scores, "--env", "wall", "--results", str(tmp_path / "results")]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert scores in err
    assert re.search(message, err), err


def test_audit_names_a_missing_column_and_a_missing_pool(tmp_path: Path, capsys) -> None:
    _stored_pool(tmp_path / "results")
    path = tmp_path / "s.parquet"
    pq.write_table(pa.table({"anchor_id": [0], "cand_id": [0]}), path)
    base = ["audit", "--scores", str(path), "--results", str(tmp_path / "results")]
    assert main([*base, "--env", "wall"]) == 2
    assert "has no column 'score'" in capsys.readouterr().err
    assert main([*base, "--env", "pusht"]) == 2
    assert "no stored pool for env 'pusht'" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "not a readable parquet scores table"),
        (b"anchor_id,cand_id,score\n0,0,1.0\n", "not a readable parquet scores table"),
        (None, "no such file"),
    ],
)
def test_audit_names_an_unreadable_or_missing_file(
    tmp_path: Path, capsys, content: bytes | None, message: str
) -> None:
    _stored_pool(tmp_path / "results")
    path = tmp_path / "s.parquet"
    if content is not None:
        path.write_bytes(content)
    args = ["audit", "--scores", str(path), "--env", "wall", "--results", str(tmp_path / "results")]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(path) in err and message in err, err


@pytest.mark.parametrize(
    ("anchor_ids", "cand_ids", "score", "message"),
    [
        ([], [], [], "has no rows"),
        ([0, 0, 0, 0], [0, 1, 2, 7], [0.0] * 4, "anchor 0 has no candidate cand_id 7"),
        ([0, 0, 0], [0, 1, 2], [0.0, float("nan"), 1.0], "1 of 3 values .* anchor_id 0, cand_id 1"),
        ([0, 0, 0], [0, 1, 2], [0.0, float("inf"), 1.0], "not finite"),
    ],
)
def test_audit_refuses_empty_unknown_and_non_finite_scores(
    tmp_path: Path, capsys, anchor_ids, cand_ids, score, message: str
) -> None:
    _stored_pool(tmp_path / "results")
    path = tmp_path / "s.parquet"
    schema = pa.schema(
        [("anchor_id", pa.int64()), ("cand_id", pa.int64()), ("score", pa.float64())]
    )
    pq.write_table(
        pa.table({"anchor_id": anchor_ids, "cand_id": cand_ids, "score": score}, schema=schema),
        path,
    )
    args = ["audit", "--scores", str(path), "--env", "wall", "--results", str(tmp_path / "results")]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and re.search(message, err), err


def test_a_constant_scorer_is_audited_as_a_random_pick(tmp_path: Path, capsys) -> None:
    _stored_pool(tmp_path / "results")
    scores = _scores(tmp_path / "c.parquet", [0, 0, 0, 1, 1, 1], [0, 1, 2] * 2, [0.0] * 6)
    out = tmp_path / "c.csv"
    args = ["audit", "--scores", scores, "--env", "wall", "--results", str(tmp_path / "results")]
    assert main([*args, "--out", str(out)]) == 0
    row = out.read_text().splitlines()
    values = dict(zip(row[0].split(","), row[1].split(","), strict=True))
    assert float(values["hit@1"]) == pytest.approx(1 / 3)  # not 1: ties count by expectation
    assert float(values["mean_top1_regret"]) == pytest.approx(1.0)  # mean cost of a random pick


def _typed_scores(path: Path, ids: pa.DataType, score: pa.DataType, anchors: list[int]) -> str:
    """Every candidate of `anchors` scored, with the given column types (as pandas or torch
    write them: int32 ids, float32 scores)."""
    anchor_ids = [a for a in anchors for _ in range(3)]
    table = pa.table({
        "anchor_id": pa.array(anchor_ids, ids),
        "cand_id": pa.array([0, 1, 2] * len(anchors), ids),
        "score": pa.array([1.0, 2.0, 3.0] * len(anchors), score),
    })  # fmt: skip
    pq.write_table(table, path)
    return str(path)


def _audit(tmp_path: Path, scores: str, *extra: str) -> int:
    results = str(tmp_path / "results")
    return main(["audit", "--scores", scores, "--env", "wall", "--results", results,
                 "--resamples", "50", *extra])  # fmt: skip


def test_float32_scores_and_int32_ids_are_cast_with_a_note(tmp_path: Path, capsys) -> None:
    _stored_pool(tmp_path / "results")
    scores = _typed_scores(tmp_path / "f32.parquet", pa.int32(), pa.float32(), [0, 1])
    out = tmp_path / "f32.csv"
    assert _audit(tmp_path, scores, "--out", str(out)) == 0
    err = capsys.readouterr().err
    for column, was, now in (("anchor_id", "int32", "int64"), ("score", "float", "double")):
        assert f"column '{column}' is {was}; cast to {now} (exact)" in err
    wide = _typed_scores(tmp_path / "f64.parquet", pa.int64(), pa.float64(), [0, 1])
    assert _audit(tmp_path, wide, "--out", str(tmp_path / "f64.csv")) == 0
    assert (
        out.read_text().split("\n")[1].split(",")[3:]
        == ((tmp_path / "f64.csv").read_text().split("\n")[1].split(",")[3:])
    )  # the same audit as the float64 table's
    unsafe = _typed_scores(tmp_path / "i64.parquet", pa.int64(), pa.int64(), [0, 1])
    assert _audit(tmp_path, unsafe, "--out", str(tmp_path / "i64.csv")) == 2
    err = capsys.readouterr().err
    assert "column 'score' has type int64, expected double" in err and unsafe in err


def test_partial_coverage_is_warned_and_recorded(tmp_path: Path, capsys) -> None:
    _stored_pool(tmp_path / "results")
    scores = _typed_scores(tmp_path / "part.parquet", pa.int64(), pa.float64(), [1])
    out = tmp_path / "part.csv"
    assert _audit(tmp_path, scores, "--out", str(out)) == 0
    assert (
        "scores 1 of the pool's 2 anchors; the audit covers those only" in capsys.readouterr().err
    )
    header, values = (line.split(",") for line in out.read_text().splitlines())
    row = dict(zip(header, values, strict=True))
    assert (row["scored_anchors"], row["pool_anchors"], row["anchors"]) == ("1", "2", "1")


def test_an_existing_output_is_kept_unless_forced(tmp_path: Path, capsys) -> None:
    _stored_pool(tmp_path / "results")
    scores = _typed_scores(tmp_path / "s.parquet", pa.int64(), pa.float64(), [0, 1])
    out = tmp_path / "s.csv"
    out.write_text("my earlier audit\n")
    assert _audit(tmp_path, scores, "--out", str(out)) == 2
    assert "exists; pass --force" in capsys.readouterr().err
    assert out.read_text() == "my earlier audit\n"
    assert _audit(tmp_path, scores, "--out", str(out), "--force") == 0
    assert out.read_text().startswith("scores,env,split,scored_anchors,pool_anchors,")


def test_env_is_checked_against_the_configured_pools(
    tmp_path: Path, capsys, monkeypatch: pytest.MonkeyPatch
) -> None:
    _stored_pool(tmp_path / "results")
    monkeypatch.chdir(tmp_path)
    pools = {"wall": {"test": {"seeds": [0], "anchors": 2}}, "pusht": {}}
    Path("config.yaml").write_text(yaml.safe_dump({"scale": "default",
                                                   "scales": {"default": {"pools": pools}}}))  # fmt: skip
    scores = _typed_scores(tmp_path / "s.parquet", pa.int64(), pa.float64(), [0, 1])
    assert main(["audit", "--scores", scores, "--env", "Wall"]) == 2
    err = capsys.readouterr().err
    assert "--env 'Wall': expected one of ['pusht', 'wall']" in err and "config.yaml" in err


def test_store_comes_from_overlays_and_after_the_subcommand(
    tmp_path: Path, capsys, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("config.yaml").write_text("store: base-store\n")
    Path("mine.yaml").write_text("store: my-store\n")
    Records(Store(tmp_path / "my-store")).save(
        {"rule": "r", "wildcards": {}, "start": "2026-01-01T00:00:00+00:00",
         "end": "2026-01-01T00:00:05+00:00", "outputs": []}
    )  # fmt: skip
    monkeypatch.delenv("ARCBENCH_STORE", raising=False)
    assert main(["timings"]) == 2  # config.yaml's store has no records
    assert "base-store: no run records" in capsys.readouterr().err
    assert main(["timings", "--configfile", "mine.yaml"]) == 0  # the overlay's store wins
    assert main(["timings", "--store", "my-store"]) == 0  # --store after the subcommand
    assert main(["--store", "my-store", "timings"]) == 0  # and before it
    capsys.readouterr()
    assert main(["prov", "nothing.csv", "--configfile", "mine.yaml"]) == 2
    assert "nothing.csv" in capsys.readouterr().err
    Path("other.yaml").write_text("store: base-store\n")
    assert main(["timings", "--configfile", "mine.yaml", "--configfile", "other.yaml"]) == 2
    assert main(["timings", "--configfile", "missing.yaml"]) == 2
    assert "missing.yaml: no such config file" in capsys.readouterr().err
