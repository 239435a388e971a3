"""Position-level grids: BFS costs on a hand-made layout, blocked moves, FourRooms from minigrid,
and the wall-straddling anchor protocol against an independent breadth-first search."""

from __future__ import annotations

import io
from collections import deque

import numpy as np
import pyarrow.parquet as pq
import pytest

from arcbench.envs.grids import GridEnv, make, refine
from arcbench.envs.mazes import (
    U_MAZE,
    UNREACHABLE,
    bfs_distances,
    bfs_distances_many,
    four_rooms,
    goal_moves,
    parse_layout,
)
from arcbench.envs.registry import env_factory
from arcbench.formats import tables
from arcbench.pools.candidates import env_settings, make_pool, spec_from_config
from arcbench.pools.execution import execute_pool

# A hand-made layout: a wall with one gap at the bottom.
#   . # .
#   . # .
#   . . .
LAYOUT = np.array([[0, 1, 0], [0, 1, 0], [0, 0, 0]], dtype=bool)


def test_bfs_goes_around_walls() -> None:
    dist = bfs_distances(~LAYOUT, (0, 2))
    expected = np.array([[6, UNREACHABLE, 0], [5, UNREACHABLE, 1], [4, 3, 2]])
    np.testing.assert_array_equal(dist, expected)


def test_refined_costs_and_blocked_moves() -> None:
    env = GridEnv("hand", LAYOUT, k=2)
    assert env.free.shape == (6, 6) and np.array_equal(refine(LAYOUT, 2)[::2, ::2], LAYOUT)
    goal = np.array([[0.0, 5.0]])
    # from the top-left sub-cell: down 4 rows (to the gap), right 5 columns, up 4 rows = 13
    np.testing.assert_array_equal(env.true_cost(np.array([[0.0, 0.0]]), goal), [13])
    # moving right from (0, 1) hits the wall column and stays; moving up off the grid stays
    states = env.rollout(
        np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[[0.0, 1.0]], [[-1.0, 0.0]]])
    )
    np.testing.assert_array_equal(states[:, -1], [[0.0, 1.0], [0.0, 0.0]])
    assert env.success(np.array([[1.0, 4.0]]), goal)[0]  # same coarse cell as the goal
    assert not env.success(np.array([[2.0, 4.0]]), goal)[0]


def test_u_maze_layout_is_d4rl() -> None:
    walls = parse_layout(U_MAZE)
    assert walls.shape == (5, 5) and (~walls).sum() == 7
    assert (
        not walls[1, 1] and not walls[3, 1] and walls[2, 1]
    )  # the arms join only through column 3


def test_four_rooms_from_minigrid() -> None:
    walls = four_rooms(0)
    assert walls.shape == (19, 19)
    assert walls[9, 9] and walls[0].all() and walls[:, 0].all()
    # four one-cell doors in the cross of walls at x = 9 and y = 9
    assert (~walls[:, 9]).sum() == 4 - 2 and (~walls[9, :]).sum() == 2
    assert not np.array_equal(four_rooms(0), four_rooms(1))  # the seed moves the doors
    np.testing.assert_array_equal(four_rooms(3), four_rooms(3))


def test_anchors_are_reachable_and_in_different_cells() -> None:
    env = GridEnv("fourrooms", four_rooms(0), k=3)
    rng = np.random.default_rng(0)
    for _ in range(20):
        anchor = env.sample_anchor(rng, "test")
        assert env.true_cost(anchor.start[None], anchor.goal[None])[0] < UNREACHABLE
        assert not env.success(anchor.start[None], anchor.goal[None])[0]


# -- the wall-straddling protocol, checked against an independent breadth-first search ---------
SETTINGS = {"grid_k": 4, "topology": {"detour_factor": 1.5, "horizon": 8}}


def _bfs(free: np.ndarray, source: tuple[int, int]) -> dict[tuple[int, int], int]:
    """Plain queue BFS over 4-connected free cells: {cell: moves from `source`}."""
    seen, queue = {source: 0}, deque([source])
    while queue:
        r, c = queue.popleft()
        for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            cell = (r + dr, c + dc)
            inside = 0 <= cell[0] < free.shape[0] and 0 <= cell[1] < free.shape[1]
            if inside and free[cell] and cell not in seen:
                seen[cell] = seen[(r, c)] + 1
                queue.append(cell)
    return seen


def test_bfs_distances_match_a_queue_search_on_random_layouts() -> None:
    """Random layouts have walled-off pockets (unreachable cells) and goals on walls."""
    rng = np.random.default_rng(0)
    for _ in range(40):
        free = rng.random((int(rng.integers(2, 12)), int(rng.integers(2, 12)))) < 0.65
        goal = (int(rng.integers(free.shape[0])), int(rng.integers(free.shape[1])))
        expected = np.full(free.shape, UNREACHABLE, dtype=np.int64)
        for cell, moves in (_bfs(free, goal) if free[goal] else {}).items():
            expected[cell] = moves
        np.testing.assert_array_equal(bfs_distances(free, goal), expected)


def test_many_goals_in_one_search_equal_one_search_each() -> None:
    """One call over goals on walls and in separate pockets fills each goal's own row."""
    rng = np.random.default_rng(1)
    for _ in range(20):
        free = rng.random((int(rng.integers(3, 12)), int(rng.integers(3, 12)))) < 0.65
        goals = [
            (int(rng.integers(free.shape[0])), int(rng.integers(free.shape[1]))) for _ in "abcde"
        ]
        many = bfs_distances_many(free, goals)
        for goal, row in zip(goals, many, strict=True):
            np.testing.assert_array_equal(row, bfs_distances(free, goal))


def test_goal_moves_read_the_dense_search_at_each_cell() -> None:
    """The true costs' read-out (repeated goals, goals and cells on walls, cells in other
    pockets) equals the dense per-goal distances gathered at each cell."""
    rng = np.random.default_rng(2)
    for _ in range(40):
        free = rng.random((int(rng.integers(2, 14)), int(rng.integers(2, 14)))) < 0.65
        n = int(rng.integers(1, 30))
        goals = np.stack([rng.integers(0, free.shape[0], n), rng.integers(0, free.shape[1], n)], 1)
        goals[: n // 2] = goals[0]
        cells = np.stack([rng.integers(0, free.shape[0], n), rng.integers(0, free.shape[1], n)], 1)
        dense = bfs_distances_many(free, [tuple(g) for g in goals])
        expected = dense[np.arange(n), cells[:, 0], cells[:, 1]]
        np.testing.assert_array_equal(goal_moves(free, goals, cells), expected)


def _crosses(free: np.ndarray, a: np.ndarray, b: np.ndarray) -> bool:
    """Sampled at 1/100 of the segment between the cell centres."""
    points = a + 0.5 + np.linspace(0, 1, 101)[:, None] * (b - a)
    return any(not free[int(r), int(c)] for r, c in np.floor(points))


@pytest.mark.parametrize(("name", "seed"), [("umaze_straddle", 0), ("fourrooms_straddle", 1)])
def test_the_straddling_sampler_only_emits_wall_straddling_pairs(name: str, seed: int) -> None:
    env = make({**SETTINGS, "env": name}, seed)
    rng = np.random.default_rng(7)
    for _ in range(25):
        anchor = env.sample_anchor(rng, "test")
        start, goal = anchor.start.astype(int), anchor.goal.astype(int)
        from_start, from_goal = _bfs(env.free, tuple(start)), _bfs(env.free, tuple(goal))
        geodesic = from_goal[tuple(start)]
        euclid = float(np.linalg.norm(goal - start))
        assert _crosses(env.free, start, goal)
        assert geodesic >= 1.5 * euclid and geodesic > 8
        # every cell 8 moves along a shortest path is no closer to the goal than the start
        along = [c for c, d in from_start.items() if d == 8 and from_goal[c] == geodesic - 8]
        assert along and min(np.linalg.norm(np.subtract(along, goal), axis=1)) >= euclid


def test_uniform_anchors_are_not_restricted_to_straddling_pairs() -> None:
    env = make({**SETTINGS, "env": "umaze"}, 0)
    rng = np.random.default_rng(7)
    pairs = [env.sample_anchor(rng, "test") for _ in range(40)]
    assert not all(_crosses(env.free, a.start.astype(int), a.goal.astype(int)) for a in pairs)


def test_every_straddling_candidates_cost_is_the_bfs_distance_of_its_terminal() -> None:
    config = {"scale": "t", "envs": {"grid_k": 4, "families": {"umaze_straddle": {"bfs_prefix": 2,
              "straight_line": 3, "random_walk": 5, "stay": 1, "random_constant": 1}}},
              "topology": SETTINGS["topology"],
              "scales": {"t": {"pools": {"umaze_straddle": {"test": {"seeds": [0], "anchors": 6}}}}}}  # fmt: skip
    spec = spec_from_config(config, "umaze_straddle", "test")
    assert spec.horizon == 8
    settings = env_settings(config, "umaze_straddle")
    anchors, candidates = (pq.read_table(io.BytesIO(b)) for b in make_pool(spec, 0, settings))
    costs = pq.read_table(io.BytesIO(execute_pool(env_factory("umaze_straddle", settings),
                                                  anchors, candidates, tau=1)))  # fmt: skip
    env = make({**SETTINGS, "env": "umaze_straddle"}, 0)
    goals = tables.list_column(anchors, "goal")[tables.anchor_rows(anchors, candidates)]
    terminals = tables.list_column(costs, "terminal").astype(int)
    expected = [_bfs(env.free, tuple(g.astype(int)))[tuple(t)] for g, t in zip(goals, terminals, strict=True)]  # fmt: skip
    assert costs.column("true_cost").to_pylist() == expected
    assert min(expected) > 0  # the horizon is shorter than every geodesic: no candidate arrives
