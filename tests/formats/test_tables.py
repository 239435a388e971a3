"""Declared schemas: deterministic bytes regardless of row order, and checked reads."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from arcbench.formats import tables


def _cands(order: list[int]) -> bytes:
    return tables.to_bytes(
        "candidates",
        {
            "anchor_id": [0 for _ in order],
            "cand_id": order,
            "family": [f"f{i}" for i in order],
            "actions": [[float(i)] for i in order],
        },
    )


def test_rows_are_sorted_so_bytes_do_not_depend_on_input_order() -> None:
    assert _cands([0, 1, 2]) == _cands([2, 0, 1])


def test_an_already_sorted_table_writes_the_bytes_of_arrows_sort() -> None:
    """In key order (ties on the first key included) the sort is skipped; the bytes must be
    those Arrow's stable sort writes, and a string key (not checked) still sorts."""
    columns = {
        "anchor_id": [0, 0, 1, 1, 1],
        "cand_id": [0, 3, 1, 2, 5],
        "family": ["a", "b", "c", "d", "e"],
        "actions": [[float(i)] for i in range(5)],
    }
    table = pa.Table.from_arrays(
        [pa.array(columns["anchor_id"]), pa.array(columns["cand_id"]), pa.array(columns["family"])],
        names=["anchor_id", "cand_id", "family"],
    )
    assert tables._already_sorted(table, ["anchor_id", "cand_id"])
    assert not tables._already_sorted(table, ["anchor_id", "family"])  # a string key
    swapped = {k: [v[0], v[1], v[3], v[2], v[4]] for k, v in columns.items()}
    assert not tables._already_sorted(table.take([0, 1, 3, 2, 4]), ["anchor_id", "cand_id"])
    assert tables.to_bytes("candidates", columns) == tables.to_bytes("candidates", swapped)


def test_a_list_column_from_one_array_writes_the_bytes_of_its_rows() -> None:
    """Equal-length rows given as one 2-D (or deeper) array take the offsets path; the bytes
    must be those of the same rows given one by one, zero-length rows included."""
    rng = np.random.default_rng(0)
    for shape in ((5, 3, 2), (4, 0), (1, 7)):
        actions = rng.normal(size=shape)
        columns = {
            "anchor_id": [0] * shape[0],
            "cand_id": list(range(shape[0])),
            "family": ["f"] * shape[0],
        }
        as_array = tables.to_bytes("candidates", {**columns, "actions": actions})
        as_rows = tables.to_bytes("candidates", {**columns, "actions": list(actions)})
        assert as_array == as_rows


def test_read_names_the_file_and_column(tmp_path: Path) -> None:
    path = tmp_path / "bad.parquet"
    pq.write_table(pa.table({"anchor_id": [0], "cand_id": ["x"]}), path)
    with pytest.raises(
        tables.SchemaMismatch,
        match=r"bad.parquet: column 'cand_id' has type string, expected int64",
    ):
        tables.read("candidates", path)
    pq.write_table(pa.table({"anchor_id": [0]}), path)
    with pytest.raises(
        tables.SchemaMismatch, match=r"bad.parquet: candidates table has no column 'cand_id'"
    ):
        tables.read("candidates", path)


def test_anchor_rows_maps_each_row_to_its_anchor_and_names_a_missing_one() -> None:
    anchors = pa.table({"anchor_id": [5, 2, 9]})
    rows = tables.anchor_rows(anchors, pa.table({"anchor_id": [9, 9, 2, 5, 2]}))
    assert rows.tolist() == [2, 2, 1, 0, 1]
    for ids in ([2, 7], [10], [1]):
        with pytest.raises(KeyError, match=str(ids[-1])):
            tables.anchor_rows(anchors, pa.table({"anchor_id": ids}))
    empty = pa.table({"anchor_id": pa.array([], pa.int64())})
    with pytest.raises(KeyError, match="3"):
        tables.anchor_rows(empty, pa.table({"anchor_id": [3]}))
