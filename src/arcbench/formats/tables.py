"""Parquet schemas of the workflow's tables, declared once, and deterministic read/write.

Every table is long format, written with sorted rows, a fixed schema and no timestamps, so the
same content always gives the same bytes (and the same SHA-256). Reading checks the schema and
names the file, the column and the expected vs actual type on a mismatch.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from arcbench.infra.errors import ArcbenchError

F64_LIST = pa.list_(pa.float64())

ANCHORS = pa.schema(
    [
        ("env", pa.string()),
        ("split", pa.string()),
        ("seed", pa.int64()),
        ("anchor_id", pa.int64()),
        ("start", F64_LIST),
        ("goal", F64_LIST),
    ]
)
CANDIDATES = pa.schema(
    [
        ("anchor_id", pa.int64()),
        ("cand_id", pa.int64()),
        ("family", pa.string()),
        ("actions", F64_LIST),  # [horizon * action_dim] env-unit actions, row-major (t, a)
    ]
)
COSTS = pa.schema(
    [
        ("anchor_id", pa.int64()),
        ("cand_id", pa.int64()),
        ("terminal", F64_LIST),
        ("true_cost", pa.float64()),
        ("success", pa.bool_()),
        ("useful", pa.bool_()),  # per anchor: max - min true cost over its candidates > tau
    ]
)
OFFICIAL_COSTS = pa.schema(  # the official evaluation's cost of the same terminals (sensitivity)
    [
        ("anchor_id", pa.int64()),
        ("cand_id", pa.int64()),
        ("official_cost", pa.float64()),
        ("useful", pa.bool_()),  # per anchor: max - min official cost > the official tau
    ]
)
SCORES = pa.schema(
    [
        ("anchor_id", pa.int64()),
        ("cand_id", pa.int64()),
        ("score", pa.float64()),  # lower = preferred
    ]
)
ALTERNATIVES = pa.schema(  # test scores of every probe-grid alternative, for the selection audit
    [
        ("spec", pa.string()),
        ("anchor_id", pa.int64()),
        ("cand_id", pa.int64()),
        ("score", pa.float64()),
    ]
)
TERMINALS = pa.schema(  # the probe's predicted terminal position of every candidate
    [
        ("anchor_id", pa.int64()),
        ("cand_id", pa.int64()),
        ("x", pa.float64()),
        ("y", pa.float64()),
    ]
)
SORT_KEYS = {
    "alternatives": ["spec", "anchor_id", "cand_id"],
    "terminals": ["anchor_id", "cand_id"],
    "scores": ["anchor_id", "cand_id"],
    "anchors": ["anchor_id"],
    "candidates": ["anchor_id", "cand_id"],
    "costs": ["anchor_id", "cand_id"],
    "official_costs": ["anchor_id", "cand_id"],
    "episodes": ["seed", "episode", "k"],
    "mirage_probe": ["seed", "episode"],
    "gap_episodes": ["seed", "episode"],
    "diagnosis": ["objective", "budget", "k", "seed", "episode"],
    "heldout_losses": ["predictor_epochs", "trajectory"],
}
EPISODES = pa.schema(
    [
        ("env", pa.string()),
        ("model", pa.string()),
        ("seed", pa.int64()),  # the episode seed (an episode split's own, disjoint from pools')
        ("episode", pa.int64()),
        ("k", pa.int64()),  # replan interval in chunks
        ("success", pa.bool_()),  # the official criterion at the final state
        ("final_cost", pa.float64()),  # the env's true cost of the final state
        ("plans", pa.int64()),
        ("planner_queries", pa.int64()),  # candidate unrolls: plans x iterations x samples
        ("start", F64_LIST),
        ("goal", F64_LIST),
        ("plan_steps", pa.list_(pa.int64())),  # env steps executed after each plan
    ]
)
# the closed-loop gap's baseline planner: raw CEM on the world model's objective alone
RAW_PLANNER = "raw"
GAP_EPISODES = pa.schema(  # the closed-loop gap: a planner's episodes and online agreement
    [
        *EPISODES,
        ("planner", pa.string()),  # raw, a probe mixture, or pure probe-guided CEM
        ("weight", pa.float64()),  # the probe's weight in the planning cost (0 = raw)
        ("spearman", F64_LIST),  # per CEM iteration: Spearman of probe vs world-model costs
        ("argmin_agree", pa.list_(pa.int64())),  # per CEM iteration: both pick the same sample
    ]
)
MIRAGE_PROBE = pa.schema(
    [
        ("env", pa.string()),
        ("model", pa.string()),
        ("seed", pa.int64()),
        ("episode", pa.int64()),
        ("prior_regret", pa.float64()),  # top-1 regret of the first plan's fixed candidates
        ("useful", pa.bool_()),
    ]
)
# the diagnosis' oracle objective: every sample executed in the simulator, ranked by true cost
ORACLE_OBJECTIVE = "simulator"
DIAGNOSIS = pa.schema(
    [
        ("env", pa.string()),
        ("model", pa.string()),
        ("objective", pa.string()),  # the latent planning objective, or ORACLE_OBJECTIVE
        ("budget", pa.string()),  # "masking" (the study's CEM budget) or "official"
        ("iterations", pa.int64()),
        ("samples", pa.int64()),
        ("elites", pa.int64()),
        ("seed", pa.int64()),
        ("episode", pa.int64()),
        ("k", pa.int64()),
        ("success", pa.bool_()),
        ("final_cost", pa.float64()),
        ("planner_queries", pa.int64()),
    ]
)
HELDOUT_LOSSES = pa.schema(  # per predictor budget and development trajectory: its training loss
    [
        ("predictor_epochs", pa.int64()),
        ("trajectory", pa.int64()),
        ("loss", pa.float64()),
    ]
)


SCHEMAS = {
    "anchors": ANCHORS,
    "candidates": CANDIDATES,
    "costs": COSTS,
    "official_costs": OFFICIAL_COSTS,
    "scores": SCORES,
    "alternatives": ALTERNATIVES,
    "terminals": TERMINALS,
    "episodes": EPISODES,
    "mirage_probe": MIRAGE_PROBE,
    "gap_episodes": GAP_EPISODES,
    "diagnosis": DIAGNOSIS,
    "heldout_losses": HELDOUT_LOSSES,
}


# kind -> float columns that must hold finite values (a NaN compares false with everything, so a
# ranking metric would silently reward or punish it)
FINITE = {"scores": ("score",), "alternatives": ("score",)}


class SchemaMismatch(ArcbenchError):
    """A table file whose columns or types differ from the declared schema."""


class NonFiniteScores(ArcbenchError):
    """A score table holds NaN or inf; the message counts them and names the first."""


def check_finite(table: pa.Table, where: str, columns: Sequence[str] = ("score",)) -> None:
    """Refuse a table with any non-finite value in `columns`, naming how many and the first
    (anchor_id, cand_id); `where` names the file or job the values came from."""
    for name in columns:
        values = table.column(name).to_numpy(zero_copy_only=False).astype(float)
        bad = np.flatnonzero(~np.isfinite(values))
        if len(bad):
            first = int(bad[0])
            anchor, cand = (table.column(k)[first].as_py() for k in ("anchor_id", "cand_id"))
            raise NonFiniteScores(
                f"{where}: {len(bad)} of {len(values)} values of '{name}' are not finite (NaN "
                f"or inf); the first is anchor_id {anchor}, cand_id {cand} ({values[first]}); "
                "every score must be a finite float"
            )


def to_bytes(
    kind: str, columns: dict[str, Sequence | np.ndarray], metadata: dict[str, str] | None = None
) -> bytes:
    """Serialise one table of a declared kind to deterministic parquet bytes."""
    schema = SCHEMAS[kind]
    arrays = []
    for field in schema:
        values = columns[field.name]
        if pa.types.is_list(field.type):
            arrays.append(_list_array(values, field.type))
        else:
            arrays.append(pa.array(values, type=field.type))
    table = pa.Table.from_arrays(arrays, schema=schema)
    check_finite(table, f"{kind} table being written", FINITE.get(kind, ()))
    if not _already_sorted(table, SORT_KEYS[kind]):
        table = table.sort_by([(k, "ascending") for k in SORT_KEYS[kind]])
    if metadata:
        table = table.replace_schema_metadata({k: str(v) for k, v in sorted(metadata.items())})
    sink = io.BytesIO()
    pq.write_table(table, sink, compression="zstd", write_statistics=False, store_schema=True)
    return sink.getvalue()


def _already_sorted(table: pa.Table, keys: Sequence[str]) -> bool:
    """Whether the rows are already in ascending order of the numeric `keys` (a pool's costs
    and scores come in candidate order): then Arrow's stable sort would be the identity, and
    skipping it (a sort and a gather of every column) leaves the bytes unchanged. A key that
    is not numeric answers False: the table is sorted as before."""
    if not all(pa.types.is_integer(table.schema.field(k).type) for k in keys):
        return False
    tied = np.ones(max(table.num_rows - 1, 0), dtype=bool)  # pairs equal on the keys so far
    for key in keys:
        values = table.column(key).to_numpy()
        before, after = values[:-1], values[1:]
        if np.any(tied & (after < before)):
            return False
        tied &= after == before
    return True


def _list_array(values: Sequence | np.ndarray, list_type: pa.DataType) -> pa.Array:
    """A list column from rows of values. Equal-length rows given as one array become the
    column's offsets and flat values directly (no Python list per row: a paper-scale pool has
    ~10^5 rows); ragged rows go through Python lists. Both give the same Arrow array."""
    dtype = np.int64 if pa.types.is_integer(list_type.value_type) else np.float64
    if isinstance(values, np.ndarray) and values.ndim >= 2:
        flat = values.reshape(len(values), -1).astype(dtype)
        offsets = np.arange(len(flat) + 1, dtype=np.int32) * flat.shape[1]
        return pa.ListArray.from_arrays(offsets, flat.ravel(), type=list_type)
    return pa.array([np.asarray(v, dtype=dtype).ravel().tolist() for v in values], type=list_type)


def read(kind: str, path: str | Path) -> pa.Table:
    """Read a table and check it against its declared schema (and that its scores are finite);
    a missing, empty or non-parquet file is an error naming the file."""
    if not Path(path).is_file():
        raise SchemaMismatch(f"{path}: no such file (expected a parquet {kind} table)")
    try:
        table = pq.read_table(path)
    except (pa.ArrowException, OSError) as err:
        raise SchemaMismatch(f"{path}: not a readable parquet {kind} table ({err})") from err
    schema = SCHEMAS[kind]
    for field in schema:
        if field.name not in table.column_names:
            raise SchemaMismatch(
                f"{path}: {kind} table has no column '{field.name}' (expected {field.type}); columns: {table.column_names}"
            )
        actual = table.schema.field(field.name).type
        if actual != field.type:
            raise SchemaMismatch(
                f"{path}: column '{field.name}' has type {actual}, expected {field.type}"
            )
    check_finite(table, str(path), FINITE.get(kind, ()))
    return table


def anchor_rows(anchors: pa.Table, table: pa.Table) -> np.ndarray:
    """For each row of `table` (candidates, costs, scores), the row of its anchor in `anchors`
    (a sorted search, not a Python dict lookup per row: paper pools have ~10^5 rows). An anchor
    id that `anchors` lacks is a KeyError naming it."""
    ids = anchors.column("anchor_id").to_numpy().astype(np.int64)
    wanted = table.column("anchor_id").to_numpy().astype(np.int64)
    if not len(ids):
        ids = np.array([np.iinfo(np.int64).min])  # matches nothing: every wanted id is missing
    order = np.argsort(ids, kind="stable")
    rows = order[np.searchsorted(ids, wanted, sorter=order).clip(max=len(ids) - 1)]
    missing = wanted[ids[rows] != wanted]
    if len(missing):
        raise KeyError(int(missing[0]))
    return rows.astype(np.int64)


def spread_exceeds(rows: np.ndarray, n_anchors: int, cost: np.ndarray, tau: float) -> np.ndarray:
    """Per row: whether its anchor's costs spread (max - min over the anchor's rows) by more than
    `tau` - the `useful` flag of a costs table. `rows` are the rows' anchor rows (`anchor_rows`)."""
    high, low = np.full(n_anchors, -np.inf), np.full(n_anchors, np.inf)
    np.maximum.at(high, rows, cost)
    np.minimum.at(low, rows, cost)
    return (high - low)[rows] > tau


def list_column(table: pa.Table, name: str) -> np.ndarray:
    """A list<float64> column of equal-length rows as a 2-D array [rows, length]."""
    col = table.column(name).combine_chunks()
    flat = col.flatten().to_numpy()
    return flat.reshape(len(col), -1) if len(col) else flat.reshape(0, 0)
