"""Position-level grids: BFS costs on a hand-made layout, blocked moves, FourRooms from minigrid."""

from __future__ import annotations

import numpy as np

from arcbench.envs.grids import GridEnv, refine
from arcbench.envs.mazes import U_MAZE, UNREACHABLE, bfs_distances, four_rooms, parse_layout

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
