"""Executed costs: a separate artifact, deterministic, and the usefulness flag."""

from __future__ import annotations

import io

import numpy as np
import pyarrow.parquet as pq

from arcbench.envs.wall import WallEnv
from arcbench.formats import tables
from arcbench.pools.execution import execute_pool


def _pool(actions: np.ndarray) -> tuple:
    """Two anchors in the Wall env with hand-made candidates (env units)."""
    anchors = pq.read_table(
        io.BytesIO(
            tables.to_bytes(
                "anchors",
                {
                    "env": ["wall"] * 2,
                    "split": ["test"] * 2,
                    "seed": [0, 0],
                    "anchor_id": [0, 1],
                    "start": [[10.0, 10.0], [50.0, 50.0]],
                    "goal": [[20.0, 10.0], [50.0, 50.0]],
                },
            )
        )
    )
    n = actions.shape[1]
    cands = pq.read_table(
        io.BytesIO(
            tables.to_bytes(
                "candidates",
                {
                    "anchor_id": [0] * n + [1] * n,
                    "cand_id": list(range(n)) * 2,
                    "family": ["hand"] * 2 * n,
                    "actions": list(actions.reshape(2 * n, -1)),
                },
                metadata={"horizon": actions.shape[2], "action_dim": 2},
            )
        )
    )
    return anchors, cands


def test_costs_are_executed_true_distances() -> None:
    # anchor 0: move right 1 px/step (action 0.5) for 10 steps -> exactly at the goal; or stay
    # anchor 1: both candidates stay -> equal costs, so the anchor is not useful
    actions = np.zeros((2, 2, 10, 2))
    actions[0, 0, :, 0] = 0.5
    anchors, cands = _pool(actions)
    out = pq.read_table(io.BytesIO(execute_pool(lambda seed: WallEnv(), anchors, cands, tau=0.01)))
    cost = out.column("true_cost").to_numpy()
    np.testing.assert_allclose(cost, [0.0, 10 / 64, 0.0, 0.0], atol=1e-12)
    assert out.column("success").to_pylist() == [True, False, True, True]
    assert out.column("useful").to_pylist() == [True, True, False, False]
    np.testing.assert_allclose(tables.list_column(out, "terminal")[0], [20.0, 10.0])


def test_costs_bytes_are_deterministic() -> None:
    rng = np.random.default_rng(0)
    anchors, cands = _pool(rng.normal(0, 0.5, size=(2, 3, 10, 2)))
    first = execute_pool(lambda seed: WallEnv(), anchors, cands, tau=0.01)
    assert first == execute_pool(lambda seed: WallEnv(), anchors, cands, tau=0.01, chunk=2)
