"""The action-only probe of the closed-loop gap on the real Wall simulator: its training data
are the train candidates' prefixes executed and checked against the costs, one probe per plan
length, and its planning cost is the predicted terminal's distance to the goal."""

from __future__ import annotations

import io

import numpy as np
import pyarrow.parquet as pq
import pytest
import torch
from tiny import tiny_model

from arcbench.envs.wall import WallEnv
from arcbench.formats import tables
from arcbench.infra.errors import ArcbenchError
from arcbench.planning.action_probe import (
    ProbeCost,
    ProbeDataError,
    action_features,
    fit_probes,
    prefix_data,
)
from arcbench.planning.episodes import SimulatorCost
from arcbench.pools.execution import execute_pool

LINEAR = {"family": "linear_dynamics"}


def _read(data: bytes) -> object:
    return pq.read_table(io.BytesIO(data))


def _pool(n: int, seed: int = 0) -> tuple:
    """`n` candidates of 30 small random env steps from each of two left-room starts (open
    space: a Wall step moves the dot by exactly 2 * action there)."""
    rng = np.random.default_rng(seed)
    starts = [[12.0, 20.0], [14.0, 40.0]]
    anchors = _read(tables.to_bytes("anchors", {
        "env": ["wall"] * 2, "split": ["train"] * 2, "seed": [1, 1], "anchor_id": [0, 1],
        "start": starts, "goal": [[20.0, 30.0]] * 2}))  # fmt: skip
    actions = rng.uniform(-0.1, 0.1, size=(2 * n, 30, 2))
    candidates = _read(tables.to_bytes(
        "candidates",
        {"anchor_id": [0] * n + [1] * n, "cand_id": list(range(n)) * 2,
         "family": ["random_iid"] * 2 * n, "actions": list(actions.reshape(2 * n, -1))},
        metadata={"horizon": 30, "action_dim": 2},
    ))  # fmt: skip
    costs = _read(execute_pool(lambda seed: WallEnv(), anchors, candidates, tau=0.01))
    return anchors, candidates, costs, actions, np.repeat(starts, n, axis=0)


def test_prefix_data_holds_the_displacement_after_every_chunk() -> None:
    anchors, candidates, costs, actions, starts = _pool(3)
    data = np.load(io.BytesIO(prefix_data(lambda s: WallEnv(), anchors, candidates, costs, "c")))
    assert data["displacement"].shape == (6, 6, 2)
    np.testing.assert_array_equal(data["actions"], actions)
    states = WallEnv().rollout(starts, actions)
    for length in range(1, 7):
        moved = states[:, 5 * length] - starts
        np.testing.assert_array_equal(data["displacement"][:, length - 1], moved)
        np.testing.assert_allclose(moved, 2 * actions[:, : 5 * length].sum(axis=1), atol=1e-12)


def test_prefix_data_refuses_terminals_that_differ_from_the_costs() -> None:
    anchors, candidates, costs, *_ = _pool(2)
    terminal = tables.list_column(costs, "terminal").copy()
    terminal[3, 1] += 1e-9
    index = costs.schema.get_field_index("terminal")
    tampered = costs.set_column(index, "terminal", [list(terminal)])
    with pytest.raises(ProbeDataError, match=r"train/costs.parquet: 1 executed terminals .* "
                       r"anchor_id 1, cand_id 1"):  # fmt: skip
        prefix_data(lambda s: WallEnv(), anchors, candidates, tampered, "train/costs.parquet")


def test_one_probe_per_plan_length_and_its_cost_is_the_predicted_terminals_distance() -> None:
    anchors, candidates, costs, *_ = _pool(40)
    data = np.load(io.BytesIO(prefix_data(lambda s: WallEnv(), anchors, candidates, costs, "c")))
    probes = fit_probes(dict(data), LINEAR, seed=0, threads=1)
    assert sorted(probes) == [1, 2, 3, 4, 5, 6]
    assert probes[3].n_features_in_ == action_features(np.zeros((1, 15, 2))).shape[1] == 32
    model, env = tiny_model(), WallEnv()
    state, goal = np.array([13.0, 25.0]), np.array([20.0, 30.0])
    probe = ProbeCost(probes, env, model.normalisation, goal)
    oracle = SimulatorCost(model, env, goal)
    probe.observe(state)
    oracle.observe(state)
    samples = 0.2 * torch.randn(3, 16, 10, generator=torch.Generator().manual_seed(0))
    # in open space a linear probe is exact: its cost is the true distance (Wall divides by 64)
    torch.testing.assert_close(probe(samples), 64 * oracle(samples), atol=1e-4, rtol=0)
    with pytest.raises(ArcbenchError, match="no probe for plan length 7"):
        probe(torch.zeros(7, 4, 10))
