"""Maze layouts shared by the continuous PointMaze and the position-level grids.

Layouts are bool arrays `walls[row, col]`. The D4RL string convention is kept: rows are
separated by a backslash, and in PointMaze the row index is world x and the column index world y.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import shortest_path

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
    """Moves from every cell to `goal` over 4-connected free cells (UNREACHABLE elsewhere)."""
    return bfs_distances_many(free, [goal])[0]


def bfs_distances_many(free: np.ndarray, goals: Sequence[tuple[int, int]]) -> np.ndarray:
    """`bfs_distances` for each goal, stacked (goals x rows x cols).

    Breadth-first searches in compiled code (scipy's csgraph, unit weights) over the free
    cells' graph, which is built once per layout; all goals go in one call, because on a
    small layout scipy's per-call checks cost more than the search itself (and a level-by-level
    numpy search cost a whole-array pass per distance level).
    """
    dist = np.full((len(goals), *free.shape), UNREACHABLE, dtype=np.int64)
    sources = [i for i, goal in enumerate(goals) if free[goal]]
    if not sources:
        return dist
    graph, index = _free_graph(free.shape, free.tobytes())
    nodes = [index[goals[i]] for i in sources]
    moves = shortest_path(graph, directed=True, unweighted=True, indices=nodes)
    reached = np.isfinite(moves)  # [sources, free cells]; a goal's own component only
    block = np.full(moves.shape, UNREACHABLE, dtype=np.int64)
    block[reached] = moves[reached].astype(np.int64)
    dist.reshape(len(goals), -1)[np.array(sources)[:, None], np.flatnonzero(free.ravel())] = block
    return dist


def goal_moves(free: np.ndarray, goals: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """Moves from each cell `cells[i]` to its goal `goals[i]` ([N, 2] integer rows and
    columns), UNREACHABLE where none: equal to a gather from `bfs_distances_many`, without
    its dense goals x rows x cols grid. One search per distinct goal, all in one call; the
    distances stay over the free cells' nodes, and only the N wanted ones are read out (on
    a four-rooms layout the dense grid's fill and scatter were a fifth of a pool's execution).
    """
    graph, index = _free_graph(free.shape, free.tobytes())
    goal_node = index[goals[:, 0], goals[:, 1]]  # -1: the goal is a wall cell
    cell_node = index[cells[:, 0], cells[:, 1]]
    out = np.full(len(cells), UNREACHABLE, dtype=np.int64)
    open_goal = goal_node >= 0
    searched, row = np.unique(goal_node[open_goal], return_inverse=True)
    if not len(searched):
        return out
    moves = shortest_path(graph, directed=True, unweighted=True, indices=searched)
    goal_row = np.full(len(goals), -1)
    goal_row[open_goal] = row  # each cell's goal's row of `moves`
    wanted = np.flatnonzero(open_goal & (cell_node >= 0))
    found = moves[goal_row[wanted], cell_node[wanted]]
    reached = np.isfinite(found)
    out[wanted[reached]] = found[reached].astype(np.int64)
    return out


@functools.lru_cache(maxsize=64)
def _free_graph(shape: tuple[int, int], packed: bytes) -> tuple[Any, np.ndarray]:
    """The 4-neighbour graph of a layout's free cells (CSR, both directions of every edge, so
    the search needs no symmetrising pass) and each cell's node index."""
    free = np.frombuffer(packed, dtype=bool).reshape(shape)
    index = np.full(shape, -1, dtype=np.int64)
    index[free] = np.arange(int(free.sum()))
    down, right = free[:-1] & free[1:], free[:, :-1] & free[:, 1:]
    a = np.concatenate([index[:-1][down], index[:, :-1][right]])
    b = np.concatenate([index[1:][down], index[:, 1:][right]])
    n = int(free.sum())
    rows, cols = np.concatenate([a, b]), np.concatenate([b, a])
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n)).tocsr()
    return graph, index


def clear_search_caches() -> None:
    """Forget the layouts' graphs, so that a benchmark times its searches cold."""
    _free_graph.cache_clear()
