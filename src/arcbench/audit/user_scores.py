"""A user's own score table, checked against a stored pool before `arcbench audit` summarises it.

Users write score tables from pandas, numpy or torch, which default to float32 scores and
int32 ids more often than not. Those widen to the declared float64 / int64 without losing a
value, so they are cast, with a note; anything else that differs (a narrowing, a string, an
unsigned 64-bit id) is refused naming the column and both types. Then the table must fit the
pool: known anchors, every candidate of a scored anchor scored once. A table may score only
some of the pool's anchors; the audit then covers those only and says so.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from arcbench.formats import tables
from arcbench.infra.errors import ArcbenchError

# the casts that keep every value: (from, to)
SAFE_CASTS = {
    (pa.int8(), pa.int64()), (pa.int16(), pa.int64()), (pa.int32(), pa.int64()),
    (pa.uint8(), pa.int64()), (pa.uint16(), pa.int64()), (pa.uint32(), pa.int64()),
    (pa.float16(), pa.float64()), (pa.float32(), pa.float64()),
}  # fmt: skip


@dataclass(frozen=True)
class UserScores:
    """A checked score table, the pool's costs of the anchors it scores, and what was done."""

    scores: pa.Table
    costs: pa.Table
    casts: list[str]  # one note per column cast safely
    scored_anchors: int
    pool_anchors: int


def read_scores(path: str | Path) -> tuple[pa.Table, list[str]]:
    """The score table at `path` in the declared schema: safe widenings cast (a note each),
    any other type refused; non-finite scores refused, naming the first."""
    if not Path(path).is_file():
        raise tables.SchemaMismatch(f"{path}: no such file (expected a parquet scores table)")
    try:
        table = pq.read_table(path)
    except (pa.ArrowException, OSError) as err:
        raise tables.SchemaMismatch(f"{path}: not a readable parquet scores table ({err})") from err
    casts = []
    for field in tables.SCHEMAS["scores"]:
        if field.name not in table.column_names:
            raise tables.SchemaMismatch(
                f"{path}: scores table has no column '{field.name}' (expected {field.type}); "
                f"columns: {table.column_names}"
            )
        actual = table.schema.field(field.name).type
        if actual == field.type:
            continue
        if (actual, field.type) not in SAFE_CASTS:
            raise tables.SchemaMismatch(
                f"{path}: column '{field.name}' has type {actual}, expected {field.type} (only "
                "widening casts are made: int8/16/32 and uint8/16/32 to int64, float16/32 to "
                "double)"
            )
        index = table.column_names.index(field.name)
        table = table.set_column(index, field.name, table.column(field.name).cast(field.type))
        casts.append(f"{path}: column '{field.name}' is {actual}; cast to {field.type} (exact)")
    tables.check_finite(table, str(path), tables.FINITE["scores"])
    return table, casts


def user_scores(path: str | Path, costs: pa.Table) -> UserScores:
    """A user's score table checked against a pool's costs: the declared columns, known
    anchors, and every candidate of each scored anchor (errors name the file, column, anchor or
    candidate)."""
    scores, casts = read_scores(path)
    pool = costs.select(["anchor_id", "cand_id"]).to_pandas()
    given = scores.select(["anchor_id", "cand_id"]).to_pandas()
    unknown = sorted(set(given["anchor_id"]) - set(pool["anchor_id"]))
    if unknown:
        raise ArcbenchError(
            f"{path}: anchor_id {unknown[:5]} not in the pool ({len(unknown)} unknown); "
            f"the pool has anchor_id {int(pool['anchor_id'].min())}..{int(pool['anchor_id'].max())}"
        )
    if given.empty:
        raise ArcbenchError(f"{path}: the score table has no rows (expected one per candidate)")
    merged = given.merge(pool, how="left", indicator=True)
    strange = merged[
        (merged["_merge"] == "left_only") & merged["anchor_id"].isin(pool["anchor_id"])
    ]
    if len(strange):
        first = strange.iloc[0]
        raise ArcbenchError(
            f"{path}: anchor {int(first['anchor_id'])} has no candidate cand_id "
            f"{int(first['cand_id'])} in the pool ({len(strange)} unknown candidates)"
        )
    if given.duplicated().any():
        dup = given[given.duplicated()].iloc[0].to_dict()
        raise ArcbenchError(f"{path}: candidate {dup} is scored more than once")
    scored = pool[pool["anchor_id"].isin(set(given["anchor_id"]))]
    missing = scored.merge(given, how="left", indicator=True).query("_merge == 'left_only'")
    if len(missing):
        first = missing.iloc[0]
        raise ArcbenchError(
            f"{path}: anchor {int(first['anchor_id'])} has no score for cand_id "
            f"{int(first['cand_id'])} ({len(missing)} candidates of scored anchors unscored); "
            "every candidate of a scored anchor needs a score"
        )
    keep = pc.is_in(costs.column("anchor_id"), value_set=scores.column("anchor_id"))
    return UserScores(
        scores,
        costs.filter(keep),
        casts,
        int(given["anchor_id"].nunique()),
        int(pool["anchor_id"].nunique()),
    )
