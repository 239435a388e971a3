"""True costs: every candidate executed in the real simulator from its anchor's start state.

The result (`costs`: terminal state, true cost, success, and the per-anchor usefulness flag) is a
separate artifact from the pool, so that no deployable scorer ever has it among its inputs.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pyarrow as pa

from arcbench.envs.base import Env
from arcbench.formats import tables


def execute_pool(
    env_factory: Callable[[int], Env],
    anchors: pa.Table,
    candidates: pa.Table,
    tau: float,
    progress: Callable[[int], None] | None = None,
    chunk: int = 8192,
) -> bytes:
    """Execute every candidate from its anchor's start and compare the terminal to the goal.

    Candidates of anchors that share an env (one pool seed) are executed in chunks of `chunk`
    rows: batch-first simulators vectorise over a chunk, and progress is reported per chunk.
    The numpy simulators pay a fixed cost per step and call, so the chunk is large (8192 rows
    of 31 states are a few MB): Wall ran at 0.55x its step loop in chunks of 512.
    """
    horizon = int(candidates.schema.metadata[b"horizon"])
    action_dim = int(candidates.schema.metadata[b"action_dim"])
    seeds = anchors.column("seed").to_numpy()
    starts = tables.list_column(anchors, "start")
    goals = tables.list_column(anchors, "goal")

    cand_anchor = candidates.column("anchor_id").to_numpy()
    actions = tables.list_column(candidates, "actions").reshape(
        len(cand_anchor), horizon, action_dim
    )
    rows = tables.anchor_rows(anchors, candidates)
    terminal = np.empty((len(cand_anchor), starts.shape[1]))
    cost = np.empty(len(cand_anchor))
    success = np.empty(len(cand_anchor), dtype=bool)
    for seed in np.unique(seeds):
        env = env_factory(int(seed))
        members = np.flatnonzero(seeds[rows] == seed)
        for lo in range(0, len(members), chunk):
            idx = members[lo : lo + chunk]
            terminal[idx] = env.rollout(starts[rows[idx]], actions[idx])[:, -1]
            cost[idx] = env.true_cost(terminal[idx], goals[rows[idx]])
            success[idx] = env.success(terminal[idx], goals[rows[idx]])
            if progress is not None:
                progress(len(idx))
    high, low = np.full(len(starts), -np.inf), np.full(len(starts), np.inf)
    np.maximum.at(high, rows, cost)  # per anchor row: `rows` already groups the candidates
    np.minimum.at(low, rows, cost)
    useful = (high - low)[rows] > tau  # an anchor is useful when its costs spread past tau
    return tables.to_bytes(
        "costs",
        {
            "anchor_id": cand_anchor,
            "cand_id": candidates.column("cand_id").to_numpy(),
            "terminal": terminal,
            "true_cost": cost,
            "success": success,
            "useful": useful,
        },
    )
