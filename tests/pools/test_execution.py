"""Executed costs: a separate artifact, deterministic, and the usefulness flag."""

from __future__ import annotations

import io
import os
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from arcbench.envs.registry import env_factory
from arcbench.envs.wall import WallEnv
from arcbench.formats import tables
from arcbench.infra.config import load_yaml
from arcbench.pools.candidates import PoolSpec, make_pool
from arcbench.pools.execution import execute_pool

REPO = Path(__file__).resolve().parents[2]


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


@pytest.mark.parametrize("env_name", ["pusht", "metaworld", "pointmaze"])
def test_costs_in_forked_workers_equal_one_process(env_name: str) -> None:
    """The pieces run in other processes, on envs that executed other pieces before (or none):
    the bytes are those of one process, because each candidate starts from a restored state."""
    families = tuple(load_yaml(REPO / "config.yaml")["envs"]["families"][env_name].items())
    spec = PoolSpec(env_name, "test", (0, 1), 1, families, 30)  # one anchor a seed: 8 pieces
    anchors, cands = (pq.read_table(io.BytesIO(b)) for b in make_pool(spec, 0, {"grid_k": 4}))
    factory = env_factory(env_name, {"grid_k": 4})
    one = execute_pool(factory, anchors, cands, tau=0.01)
    seen: list[int] = []
    assert execute_pool(factory, anchors, cands, tau=0.01, progress=seen.append, workers=2) == one
    assert sum(seen) == cands.num_rows and len(seen) >= 8  # at least four pieces per worker


class _CrashingWall(WallEnv):
    """A simulator that dies mid-pool (as a segfaulting native library would)."""

    def rollout(self, start_states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        os._exit(3)


def test_a_worker_that_dies_fails_the_job_instead_of_hanging_it() -> None:
    anchors, cands = _pool(np.zeros((2, 2, 10, 2)))
    with pytest.raises(BrokenProcessPool):
        execute_pool(lambda seed: _CrashingWall(), anchors, cands, tau=0.01, workers=2)
