"""Position-level grids for the topology-stress audits (U-Maze, MiniGrid FourRooms).

Each coarse cell is split into k x k sub-cells; the agent moves one sub-cell per step in one of
four directions (or stays); a move into a wall or off the grid leaves it in place. The true cost
is the breadth-first number of moves from the terminal sub-cell to the goal sub-cell, so it
follows the maze's topology where Euclidean or Manhattan distance cuts through walls.

Two anchor protocols, each its own env name (so each has its own pools, costs and locks):
- `uniform` (`umaze`, `fourrooms`): start and goal uniform over free sub-cells in different
  coarse cells. Most such pairs see each other, so terminal distance is often a fair proxy;
- `wall_straddling` (`umaze_straddle`, `fourrooms_straddle`): the straight segment between
  start and goal crosses a wall, the breadth-first distance exceeds the Euclidean one by at
  least `detour_factor`, and exceeds the candidate horizon, so that no candidate reaches the
  goal and the choice is between going around (breadth-first better) and pushing toward the
  wall (Euclidean better). Terminal distance is then unfaithful by construction, not by luck.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from arcbench.envs import families
from arcbench.envs.base import Anchor, Env
from arcbench.envs.mazes import (
    U_MAZE,
    UNREACHABLE,
    bfs_distances_many,
    four_rooms,
    goal_moves,
    parse_layout,
)
from arcbench.envs.registry import WALL_STRADDLING, topology_protocol

MOVES = np.array(
    [[0, 0], [-1, 0], [1, 0], [0, -1], [0, 1]], dtype=float
)  # stay, up, down, left, right


@dataclass(frozen=True)
class Straddling:
    """The wall-straddling protocol: breadth-first / Euclidean distance >= `detour_factor`, and
    breadth-first distance > `horizon` (the protocol's candidate horizon)."""

    detour_factor: float
    horizon: int


def segment_crosses_wall(free: np.ndarray, a: np.ndarray, b: np.ndarray) -> bool:
    """Does the straight segment between the centres of sub-cells `a` and `b` pass through a
    wall sub-cell? Every sub-cell the segment touches is visited (sampled at 1/8 of a cell,
    finer than any cell it can skip), so a wall it only grazes counts too."""
    steps = max(1, int(np.ceil(8 * np.abs(b - a).max())))
    points = a + 0.5 + np.linspace(0.0, 1.0, steps + 1)[:, None] * (b - a)
    cells = np.floor(points).astype(int)
    return not bool(free[cells[:, 0], cells[:, 1]].all())


def refine(walls: np.ndarray, k: int) -> np.ndarray:
    """Split every coarse cell into k x k sub-cells."""
    return np.kron(walls.astype(np.uint8), np.ones((k, k), dtype=np.uint8)).astype(bool)


class GridEnv(Env):
    """A coarse wall layout at sub-cell resolution. State = (row, col) of the sub-cell."""

    state_dim = 2
    action_dim = 2
    proprio_dim = 2

    def __init__(
        self, name: str, walls: np.ndarray, k: int, straddling: Straddling | None = None
    ) -> None:
        self.name = name
        self.k = k
        self.coarse = walls
        self.free = ~refine(walls, k)
        self.straddling = straddling
        self._dist_cache: dict[tuple[int, int], np.ndarray] = {}

    def free_cells(self) -> np.ndarray:
        """All free sub-cells as [M, 2] (row, col), in row-major order."""
        return np.argwhere(self.free)

    def sample_anchor(self, rng: np.random.Generator, split: str) -> Anchor:
        """Start and goal uniform over free sub-cells, in different coarse cells, goal
        reachable - and, under the wall-straddling protocol, straddling a wall (rejection
        sampling from the anchor's own stream)."""
        cells = self.free_cells()
        while True:
            start, goal = cells[rng.choice(len(cells), size=2, replace=False)]
            if tuple(start // self.k) == tuple(goal // self.k):
                continue
            geodesic = self.distances(goal)[tuple(start)]
            if geodesic != UNREACHABLE and self.admits(start, goal, int(geodesic)):
                return Anchor(start=start.astype(float), goal=goal.astype(float))

    def admits(self, start: np.ndarray, goal: np.ndarray, geodesic: int) -> bool:
        """Whether the protocol takes a reachable start/goal pair (uniform: every one)."""
        rule = self.straddling
        if rule is None:
            return True
        euclidean = float(np.linalg.norm(goal - start))
        return (
            geodesic > rule.horizon
            and geodesic >= rule.detour_factor * euclidean
            and segment_crosses_wall(self.free, start, goal)
            and self.detour_leads_away(start, goal, geodesic, rule.horizon)
        )

    def detour_leads_away(
        self, start: np.ndarray, goal: np.ndarray, geodesic: int, horizon: int
    ) -> bool:
        """Whether every shortest path, after `horizon` moves, is no closer to the goal in
        straight-line terms than the start: going around is Euclidean-worse for the whole
        horizon, so the choice is between going around and pushing toward the wall. The
        cells `horizon` moves along some shortest path are those at breadth-first distance
        `horizon` from the start and `geodesic - horizon` from the goal."""
        on_path = (self.distances(start) == horizon) & (self.distances(goal) == geodesic - horizon)
        cells = np.argwhere(on_path)
        return bool(np.linalg.norm(cells - goal, axis=1).min() >= np.linalg.norm(start - goal))

    def distances(self, goal: Iterable[float]) -> np.ndarray:
        return self._search([goal])[0]

    def _search(self, goals: Iterable[Iterable[float]]) -> list[np.ndarray]:
        """Breadth-first distances to each goal: the ones not yet cached in one search call."""
        keys = [tuple(int(v) for v in goal) for goal in goals]
        missing = list(dict.fromkeys(k for k in keys if k not in self._dist_cache))
        if missing:
            self._dist_cache.update(
                zip(missing, bfs_distances_many(self.free, missing), strict=True)
            )
        return [self._dist_cache[k] for k in keys]

    def rollout(self, start_states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """Actions are unit moves (drow, dcol) in env units; blocked moves stay put."""
        states = np.empty((len(start_states), actions.shape[1] + 1, 2))
        states[:, 0] = start_states
        h, w = self.free.shape
        for t in range(actions.shape[1]):
            cur = states[:, t]
            nxt = cur + actions[:, t]
            r, c = nxt[:, 0].astype(int), nxt[:, 1].astype(int)
            inside = (r >= 0) & (r < h) & (c >= 0) & (c < w)
            ok = inside.copy()
            ok[inside] = self.free[r[inside], c[inside]]
            states[:, t + 1] = np.where(ok[:, None], nxt, cur)
        return states

    def render(self, states: np.ndarray, size: int) -> np.ndarray:
        """Top-down: white free cells, grey walls, the agent's sub-cell red (nearest-neighbour)."""
        h, w = self.free.shape
        rows = (np.arange(size) * h // size)[:, None]
        cols = (np.arange(size) * w // size)[None, :]
        base = np.where(self.free[rows, cols][..., None], 255, 100).astype(np.uint8)
        img = np.repeat(np.broadcast_to(base, (size, size, 1)), 3, axis=-1)
        out = np.repeat(img[None], len(states), axis=0)
        agent = (rows[None] == states[:, 0, None, None].astype(int)) & (
            cols[None] == states[:, 1, None, None].astype(int)
        )
        out[agent] = (220, 30, 30)
        return out

    def proprio(self, states: np.ndarray) -> np.ndarray:
        return states[:, :2].copy()

    def true_cost(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """Breadth-first moves from each terminal sub-cell to its goal sub-cell: one search per
        distinct goal, all in one call, read out at the terminals only (`goal_moves`). Not
        cached: a pool's execution searches each of its goals once."""
        return goal_moves(self.free, goal.astype(int), terminal.astype(int)).astype(float)

    def success(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """Reaching the goal's coarse cell."""
        return np.all(terminal.astype(int) // self.k == goal.astype(int) // self.k, axis=1)


# -- candidate families (unit moves) ------------------------------------------------------------
def bfs_prefix(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """The first moves of shortest paths to the goal (two tie-breaking orders), then stay."""
    assert isinstance(env, GridEnv)
    dist = env.distances(anchor.goal)
    orders = [MOVES[1:], MOVES[1:][::-1]]
    out = np.zeros((n, horizon, 2))
    for i in range(n):
        pos = anchor.start.astype(int)
        for t in range(horizon):
            if dist[tuple(pos)] == 0:
                break
            options = [m for m in orders[i % 2].astype(int) if _free(env, pos + m)]
            best = min(options, key=lambda m: dist[tuple(pos + m)])
            out[i, t] = best
            pos = pos + best
    return out


def _free(env: GridEnv, cell: np.ndarray) -> bool:
    h, w = env.free.shape
    return 0 <= cell[0] < h and 0 <= cell[1] < w and bool(env.free[tuple(cell)])


def straight_line(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """Moves that close the row/column gap ignoring walls: rows first, columns first, alternating."""
    d = (anchor.goal - anchor.start).astype(int)
    row_moves = [np.array([np.sign(d[0]), 0])] * abs(d[0])
    col_moves = [np.array([0, np.sign(d[1])])] * abs(d[1])
    alternating = [m for pair in zip(row_moves, col_moves, strict=False) for m in pair]
    alternating += row_moves[len(col_moves) :] + col_moves[len(row_moves) :]
    plans = [row_moves + col_moves, col_moves + row_moves, alternating]
    out = np.zeros((n, horizon, 2))
    for i in range(n):
        plan = plans[i % 3][:horizon]
        if plan:
            out[i, : len(plan)] = plan
    return out


def random_walk(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    return MOVES[1:][rng.integers(0, 4, size=(n, horizon))]


def random_constant_move(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    return np.repeat(MOVES[1:][rng.integers(0, 4, size=(n, 1))], horizon, axis=1)


FAMILIES = {
    "bfs_prefix": bfs_prefix,
    "straight_line": straight_line,
    "random_walk": random_walk,
    "stay": families.zero_action,
    "random_constant": random_constant_move,
}


def make(settings: dict, pool_seed: int) -> GridEnv:
    """U-Maze is fixed; a FourRooms pool seed is also its door seed (under either protocol,
    so the two protocols' pools share their layouts)."""
    name = settings["env"]
    layout, protocol = topology_protocol(name)
    walls = parse_layout(U_MAZE) if layout == "umaze" else four_rooms(pool_seed)
    rule = None
    if protocol == WALL_STRADDLING:
        topology = settings["topology"]
        rule = Straddling(float(topology["detour_factor"]), int(topology["horizon"]))
    return GridEnv(name, walls, int(settings["grid_k"]), rule)
