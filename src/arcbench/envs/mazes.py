"""Maze layouts shared by the continuous PointMaze and the position-level grids.

Layouts are bool arrays `walls[row, col]`. The D4RL string convention is kept: rows are
separated by a backslash, and in PointMaze the row index is world x and the column index world y.
"""

from __future__ import annotations

import os

import numpy as np

UNREACHABLE = np.iinfo(np.int64).max

U_MAZE = "#####\\#GOO#\\###O#\\#OOO#\\#####"


def parse_layout(maze: str) -> np.ndarray:
    """D4RL maze string -> walls[row, col] (True where '#')."""
    rows = maze.split("\\")
    if len({len(r) for r in rows}) != 1:
        raise ValueError(f"maze rows have different lengths: {rows}")
    return np.array([[ch == "#" for ch in row] for row in rows], dtype=bool)


def four_rooms(seed: int) -> np.ndarray:
    """The 19x19 MiniGrid FourRooms walls for a door seed, from `minigrid` itself.

    Indexed walls[y, x] (row = MiniGrid y), so it reads like MiniGrid's own render.
    """
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    from minigrid.envs import FourRoomsEnv

    env = FourRoomsEnv()
    env.reset(seed=seed)
    grid = env.unwrapped.grid
    walls = np.zeros((grid.height, grid.width), dtype=bool)
    for y in range(grid.height):
        for x in range(grid.width):
            cell = grid.get(x, y)
            walls[y, x] = cell is not None and cell.type == "wall"
    env.close()
    return walls


def bfs_distances(free: np.ndarray, goal: tuple[int, int]) -> np.ndarray:
    """Moves from every cell to `goal` over 4-connected free cells (UNREACHABLE elsewhere).

    Level-synchronous BFS on whole arrays: one numpy dilation per distance level.
    """
    dist = np.full(free.shape, UNREACHABLE, dtype=np.int64)
    frontier = np.zeros(free.shape, dtype=bool)
    frontier[goal] = free[goal]
    level = 0
    while frontier.any():
        dist[frontier] = level
        grown = np.zeros_like(frontier)
        grown[1:] |= frontier[:-1]
        grown[:-1] |= frontier[1:]
        grown[:, 1:] |= frontier[:, :-1]
        grown[:, :-1] |= frontier[:, 1:]
        frontier = grown & free & (dist == UNREACHABLE)
        level += 1
    return dist
