"""The official evaluation's cost of executed terminals, and Table 2 under it beside ours."""

from __future__ import annotations

import io

import numpy as np
import pyarrow.parquet as pq
import pytest

from arcbench.audit.cost_definitions import OFFICIAL_COSTS, official_costs
from arcbench.envs.metaworld import MetaWorldEnv
from arcbench.envs.pusht import PushTEnv
from arcbench.formats import tables
from arcbench.models.official import OFFICIAL_DIMS


def test_one_official_cost_per_released_env() -> None:
    assert set(OFFICIAL_COSTS) == set(OFFICIAL_DIMS)


def test_official_costs_are_raw_state_distances() -> None:
    """Velocity counts in PointMaze and Push-T, pixels are not rescaled, and Push-T's angle
    difference is not wrapped: each where our cost differs."""
    maze = OFFICIAL_COSTS["pointmaze"](
        np.array([[1.0, 1.0, 3.0, 4.0]]), np.array([[1.0, 1.0, 0, 0]])
    )
    assert maze.tolist() == [5.0]
    wall = OFFICIAL_COSTS["wall"](np.array([[10.0, 10.0]]), np.array([[13.0, 14.0]]))
    assert wall.tolist() == [5.0]
    terminal = np.array([[0.0, 0, 0, 0, 6.2, 0, 0]])
    goal = np.array([[0.0, 0, 0, 0, 0.1, 0, 0]])
    assert OFFICIAL_COSTS["pusht"](terminal, goal) == pytest.approx([6.1])
    assert PushTEnv().true_cost(terminal, goal) == pytest.approx([(2 * np.pi - 6.1) / np.pi])


def test_metaworld_cost_is_tcp_to_target_of_the_simulators_state() -> None:
    env = MetaWorldEnv()
    try:
        start = env.random_start(np.random.default_rng(0))
        states = env.rollout(start[None], np.full((1, 5, 4), 0.5))[0]
    finally:
        env.close()
    expected = np.linalg.norm(env.tcp(states) - env.target(states), axis=1)
    np.testing.assert_array_equal(OFFICIAL_COSTS["metaworld"](states, states[:1]), expected)


def pool(ours: dict[int, list[float]], goals: dict[int, list[float]], terminals: dict[int, list]):
    anchors = tables.to_bytes(
        "anchors",
        {
            "env": ["wall"] * len(goals),
            "split": ["test"] * len(goals),
            "seed": [0] * len(goals),
            "anchor_id": list(goals),
            "start": [[0.0, 0.0]] * len(goals),
            "goal": list(goals.values()),
        },
    )
    ids = [(a, c) for a, costs in ours.items() for c in range(len(costs))]
    costs = tables.to_bytes(
        "costs",
        {
            "anchor_id": [a for a, _ in ids],
            "cand_id": [c for _, c in ids],
            "terminal": [terminals[a][c] for a, c in ids],
            "true_cost": [ours[a][c] for a, c in ids],
            "success": [False] * len(ids),
            "useful": [np.ptp(ours[a]) > 0.01 for a, _ in ids],
        },
    )
    read = lambda b: pq.read_table(io.BytesIO(b))  # noqa: E731
    return read(anchors), read(costs)


def test_official_costs_table_and_its_useful_rule() -> None:
    goals = {0: [10.0, 10.0], 1: [40.0, 40.0]}
    terminals = {0: [[10.0, 10.0], [13.0, 14.0]], 1: [[40.0, 40.5], [40.0, 40.2]]}
    anchors, costs = pool({0: [0.0, 0.078], 1: [0.0078, 0.003]}, goals, terminals)
    table = pq.read_table(io.BytesIO(official_costs("wall", anchors, costs, tau=0.64)))
    assert table.schema.equals(tables.SCHEMAS["official_costs"])
    assert table.column("official_cost").to_pylist() == pytest.approx([0.0, 5.0, 0.5, 0.2])
    assert table.column("useful").to_pylist() == [True, True, False, False]
    with pytest.raises(ValueError, match="umaze: no official cost"):
        official_costs("umaze", anchors, costs, tau=1.0)
