"""A closed-loop study's per-seed shards merged into the study's episodes table and
trajectories: the bytes one job running every seed would write.

Each seed of a study is a job of its own (`StudySpec.for_seed`): at paper scale one env's
masking study is hours of planning on one core, and per-seed jobs let a cluster (or a second
core) run them side by side and a stopped DAG resume at a seed. Only tables and arrays are
read here: the merge job imports neither torch nor a simulator.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pyarrow as pa

from arcbench.formats import arrays, tables
from arcbench.infra.errors import ArcbenchError

KEYS = ("seed", "episode", "k")


class ShardError(ArcbenchError):
    """Shards that do not make one study (overlapping rows, another model's episodes)."""


def merge(
    model: str,
    shard_tables: Sequence[tuple[str, pa.Table]],
    shard_trajectories: Sequence[dict[str, np.ndarray]],
) -> tuple[bytes, bytes]:
    """The episodes table and trajectories of the shards (`(path, table)` pairs, each with its
    trajectories in row order), in the (seed, episode, k) order one study job writes. A row
    key in two shards, or a shard of another model, is an error naming the file."""
    for where, table in shard_tables:
        named = (table.schema.metadata or {}).get(b"model_name", b"").decode()
        if named != model:
            raise ShardError(f"{where}: episodes of model '{named}', expected '{model}'")
    whole = pa.concat_tables([table for _, table in shard_tables])
    keys = [whole.column(k).to_numpy() for k in KEYS]
    order = np.lexsort(keys[::-1])
    ordered = [key[order] for key in keys]
    repeats = np.flatnonzero(np.all([k[1:] == k[:-1] for k in ordered], axis=0))
    if len(repeats):
        ends = np.cumsum([table.num_rows for _, table in shard_tables])
        shard = int(np.searchsorted(ends, order[repeats[0] + 1], side="right"))
        key = tuple(int(k[repeats[0]]) for k in ordered)
        raise ShardError(
            f"{shard_tables[shard][0]}: episode (seed, episode, k) {key} is in two shards"
        )
    columns = {name: whole.column(name).take(order).to_pylist() for name in whole.column_names}
    table = tables.to_bytes(
        "episodes", columns, metadata={"scorer_class": "deployable", "model_name": model}
    )
    stacked = {
        name: np.concatenate([t[name] for t in shard_trajectories])[order]
        for name in ("states", "actions")
    }
    return table, arrays.npz_bytes(stacked)
