"""Anchors and fixed candidate pools: which action sequences each anchor's scorers must rank.

Candidates are action sequences in env units (6 chunks x 5 env steps by default) drawn from named
families per environment, so the audit can ask which kinds of candidate a scorer prefers. Every
anchor and its candidates come from their own random stream, derived from (root seed, env,
split, pool seed, anchor index): adding anchors, splits or families never shifts the numbers an
existing anchor sees.

Nothing here executes a candidate: true costs are computed separately (`arcbench.execution`),
so a pool can be handed to a scorer with no outcome information in it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from arcbench import runtime
from arcbench.envs.base import Anchor, Env
from arcbench.envs.grids import MOVES, GridEnv
from arcbench.errors import ConfigError

Builder = Callable[[Env, Anchor, np.random.Generator, int, int], np.ndarray]


@dataclass(frozen=True)
class PoolSpec:
    """One env x split pool: the pool seeds and anchors per seed, and the family counts."""

    env: str
    split: str
    seeds: tuple[int, ...]
    anchors_per_seed: int
    families: tuple[tuple[str, int], ...]
    horizon: int  # env steps per candidate

    @property
    def n_candidates(self) -> int:
        return sum(n for _, n in self.families)

    def as_params(self) -> dict:
        """Plain values for Snakemake params (so a changed count reruns exactly this pool)."""
        return {
            "env": self.env,
            "split": self.split,
            "seeds": list(self.seeds),
            "anchors_per_seed": self.anchors_per_seed,
            "families": dict(self.families),
            "horizon": self.horizon,
        }

    @classmethod
    def from_params(cls, params: dict) -> PoolSpec:
        return cls(
            env=params["env"],
            split=params["split"],
            seeds=tuple(params["seeds"]),
            anchors_per_seed=int(params["anchors_per_seed"]),
            families=tuple(params["families"].items()),
            horizon=int(params["horizon"]),
        )


@dataclass
class Pool:
    """Anchors and candidates of one pool, as arrays ready for `arcbench.tables`."""

    anchors: list[tuple[int, int, Anchor]]  # (pool seed, anchor_id, anchor)
    cand_anchor: np.ndarray  # [M] anchor_id of each candidate
    cand_id: np.ndarray  # [M]
    family: list[str]  # [M]
    actions: np.ndarray  # [M, horizon, action_dim]


# -- generic families ---------------------------------------------------------------------------
def _uniform(low: float, high: float) -> Builder:
    def build(
        env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
    ) -> np.ndarray:
        return rng.uniform(low, high, size=(n, horizon, env.action_dim))

    return build


def _normal(std: float) -> Builder:
    def build(
        env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
    ) -> np.ndarray:
        return rng.normal(0.0, std, size=(n, horizon, env.action_dim))

    return build


def _constant(draw: Builder) -> Builder:
    """One random action held for the whole horizon."""

    def build(
        env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
    ) -> np.ndarray:
        return np.repeat(draw(env, anchor, rng, n, 1), horizon, axis=1)

    return build


def zero_action(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    return np.zeros((n, horizon, env.action_dim))


def _straight_to_goal(magnitudes: tuple[float, ...]) -> Builder:
    """Constant pushes straight at the goal's position, ignoring walls, at several strengths."""

    def build(
        env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
    ) -> np.ndarray:
        delta = anchor.goal[:2] - anchor.start[:2]
        direction = delta / max(np.linalg.norm(delta), 1e-12)
        mags = np.resize(np.asarray(magnitudes), n)
        return np.repeat((mags[:, None] * direction[None])[:, None, :], horizon, axis=1)

    return build


# -- navigation experts (paths through free space) ----------------------------------------------
def _closed_loop(
    env: Env, start: np.ndarray, horizon: int, policy: Callable[[np.ndarray, int], np.ndarray]
) -> np.ndarray:
    """Run a state-feedback policy for `horizon` env steps from `start` [n, S]; return its actions."""
    states = start.copy()
    actions = np.empty((len(start), horizon, env.action_dim))
    for t in range(horizon):
        actions[:, t] = policy(states, t)
        states = env.rollout(states, actions[:, t : t + 1])[:, -1]
    return actions


def _waypoint_policy(
    waypoints: np.ndarray,
    gains: np.ndarray,
    reach: float,
    act: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray],
):
    """Follow `waypoints` [W, 2] in order, advancing when within `reach`; `act` maps
    (states, targets, gains) to actions."""
    index = np.zeros(len(gains), dtype=int)

    def policy(states: np.ndarray, t: int) -> np.ndarray:
        while True:
            target = waypoints[np.minimum(index, len(waypoints) - 1)]
            near = (np.linalg.norm(states[:, :2] - target, axis=1) < reach) & (
                index < len(waypoints) - 1
            )
            if not near.any():
                return act(states, target, gains)
            index[near] += 1

    return policy


def pointmaze_expert(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """A velocity-tracking controller along the breadth-first cell path to the goal."""
    from arcbench.envs.grids import bfs_distances
    from arcbench.envs.layouts import U_MAZE, parse_layout

    free = ~parse_layout(U_MAZE)
    cell = lambda xy: (int(np.rint(xy[0] + 0.2)), int(np.rint(xy[1] + 0.2)))  # noqa: E731  qpos -> cell
    dist = bfs_distances(free, cell(anchor.goal))
    path = [cell(anchor.start)]
    while dist[path[-1]] > 0:
        r, c = path[-1]
        path.append(
            min(
                ((r + dr, c + dc) for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1))),
                key=lambda p: dist[p],
            )
        )
    waypoints = np.array([[r - 0.2, c - 0.2] for r, c in path[1:-1]] + [list(anchor.goal[:2])])
    vmax = np.resize(np.array([4.0, 2.5]), n)

    def act(states: np.ndarray, target: np.ndarray, gains: np.ndarray) -> np.ndarray:
        desired = 4.0 * (target - states[:, :2])
        speed = np.linalg.norm(desired, axis=1, keepdims=True)
        desired *= np.minimum(1.0, gains[:, None] / np.maximum(speed, 1e-12))
        return np.clip(0.5 * (desired - states[:, 2:4]), -1.0, 1.0)

    start = np.repeat(anchor.start[None], n, axis=0)
    return _closed_loop(env, start, horizon, _waypoint_policy(waypoints, vmax, 0.3, act))


def wall_expert(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """Through the door: to the door mouth on the start side, across, then to the goal."""
    from arcbench.envs import wall

    side = -1.0 if anchor.start[0] < wall.WALL_X else 1.0
    waypoints = np.array(
        [
            [wall.WALL_X + side * (wall.HALF_WIDTH + 2.0), wall.DOOR_Y],
            [wall.WALL_X - side * (wall.HALF_WIDTH + 2.0), wall.DOOR_Y],
            list(anchor.goal[:2]),
        ]
    )
    max_norm = np.resize(np.array([1.0, 0.75]), n)

    def act(states: np.ndarray, target: np.ndarray, gains: np.ndarray) -> np.ndarray:
        step = (target - states[:, :2]) / 2.0  # the env moves by 2 * action
        norm = np.linalg.norm(step, axis=1, keepdims=True)
        return step * np.minimum(1.0, gains[:, None] / np.maximum(norm, 1e-12))

    start = np.repeat(anchor.start[None], n, axis=0)
    return _closed_loop(env, start, horizon, _waypoint_policy(waypoints, max_norm, 1.0, act))


# -- grid families (unit moves) -----------------------------------------------------------------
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


GRID_FAMILIES: dict[str, Builder] = {
    "bfs_prefix": bfs_prefix,
    "straight_line": straight_line,
    "random_walk": random_walk,
    "stay": zero_action,
    "random_constant": random_constant_move,
}

FAMILIES: dict[str, dict[str, Builder]] = {
    "pointmaze": {
        "expert": pointmaze_expert,
        "straight_to_goal": _straight_to_goal((1.0, 0.5, 0.25)),
        "random_iid": _uniform(-1.0, 1.0),
        "random_constant": _constant(_uniform(-1.0, 1.0)),
        "zero_action": zero_action,
    },
    "wall": {
        "expert": wall_expert,
        "straight_to_goal": _straight_to_goal((1.0, 0.6, 0.3)),
        "random_iid": _normal(0.45),
        "random_constant": _constant(_normal(0.45)),
        "zero_action": zero_action,
    },
    "umaze": GRID_FAMILIES,
    "fourrooms": GRID_FAMILIES,
}


def families_for(env: str) -> dict[str, Builder]:
    """The candidate families of an env; Push-T and MetaWorld keep theirs beside their simulator."""
    if env == "pusht":
        from arcbench.envs import pusht

        return pusht.FAMILIES
    if env == "metaworld":
        from arcbench.envs import metaworld

        return metaworld.FAMILIES
    if env not in FAMILIES:
        raise ConfigError(
            f"no candidate families for env '{env}' (known: {[*sorted(FAMILIES), 'metaworld', 'pusht']})"
        )
    return FAMILIES[env]


# -- pools --------------------------------------------------------------------------------------
def build_pool(
    env_factory: Callable[[int], Env],
    spec: PoolSpec,
    root_seed: int,
    progress: Callable[[int], None] | None = None,
) -> Pool:
    """Sample the anchors of every pool seed and their candidates.

    `env_factory(pool_seed)` gives the env of one pool seed (FourRooms layouts depend on it).
    """
    families = families_for(spec.env)
    unknown = [name for name, _ in spec.families if name not in families]
    if unknown:
        raise ConfigError(
            f"env '{spec.env}': unknown candidate families {unknown}; expected some of {sorted(families)}"
        )
    anchors: list[tuple[int, int, Anchor]] = []
    cand_anchor, cand_id, fam, actions = [], [], [], []
    for seed_index, pool_seed in enumerate(spec.seeds):
        env = env_factory(pool_seed)
        for i in range(spec.anchors_per_seed):
            anchor_id = seed_index * spec.anchors_per_seed + i
            anchor = env.sample_anchor(
                runtime.rng(root_seed, spec.env, spec.split, pool_seed, "anchor", i), spec.split
            )
            anchors.append((pool_seed, anchor_id, anchor))
            cand_rng = runtime.rng(root_seed, spec.env, spec.split, pool_seed, "candidates", i)
            k = 0
            for name, count in spec.families:
                block = families[name](env, anchor, cand_rng, count, spec.horizon)
                for row in block:
                    cand_anchor.append(anchor_id)
                    cand_id.append(k)
                    fam.append(name)
                    actions.append(row)
                    k += 1
            if progress is not None:
                progress(1)
    return Pool(
        anchors=anchors,
        cand_anchor=np.asarray(cand_anchor, dtype=np.int64),
        cand_id=np.asarray(cand_id, dtype=np.int64),
        family=fam,
        actions=np.asarray(actions, dtype=np.float64),
    )


def pool_tables(pool: Pool, spec: PoolSpec, action_dim: int) -> tuple[bytes, bytes]:
    """The pool as deterministic parquet bytes: (anchors, candidates)."""
    from arcbench import tables

    anchors = tables.to_bytes(
        "anchors",
        {
            "env": [spec.env] * len(pool.anchors),
            "split": [spec.split] * len(pool.anchors),
            "seed": [seed for seed, _, _ in pool.anchors],
            "anchor_id": [aid for _, aid, _ in pool.anchors],
            "start": [a.start for _, _, a in pool.anchors],
            "goal": [a.goal for _, _, a in pool.anchors],
        },
    )
    candidates = tables.to_bytes(
        "candidates",
        {
            "anchor_id": pool.cand_anchor,
            "cand_id": pool.cand_id,
            "family": pool.family,
            "actions": list(pool.actions),
        },
        metadata={"horizon": spec.horizon, "action_dim": action_dim},
    )
    return anchors, candidates


def spec_from_config(config: dict, env: str, split: str) -> PoolSpec:
    """The pool spec of one env x split at the configured scale; pool seeds must be disjoint."""
    pools = config["scales"][config["scale"]]["pools"]
    if env not in pools or split not in pools[env]:
        raise ConfigError(
            f"config key scales.{config['scale']}.pools.{env}.{split}: not configured"
        )
    entry = pools[env][split]
    for other, other_entry in pools[env].items():
        shared = sorted(set(entry["seeds"]) & set(other_entry["seeds"])) if other != split else []
        if shared:
            raise ConfigError(
                f"config key scales.{config['scale']}.pools.{env}: splits '{split}' and '{other}' share pool seeds {shared}; "
                "expected disjoint seeds"
            )
    horizon = (
        config["envs"]["grid_horizon"]
        if env in ("umaze", "fourrooms")
        else config["envs"]["horizon"]
    )
    return PoolSpec(
        env=env,
        split=split,
        seeds=tuple(entry["seeds"]),
        anchors_per_seed=int(entry["anchors"]),
        families=tuple(config["envs"]["families"][env].items()),
        horizon=int(horizon),
    )


def env_settings(config: dict) -> dict:
    """The simulator settings that change pools or costs (so they are params of those rules)."""
    return {"grid_k": config["envs"]["grid_k"]}


def make_pool(
    spec: PoolSpec,
    root_seed: int,
    env_settings: dict,
    progress: Callable[[int], None] | None = None,
) -> tuple[bytes, bytes]:
    """Build one pool end to end: (anchors, candidates) parquet bytes."""
    from arcbench.envs.registry import env_factory

    factory = env_factory(spec.env, env_settings)
    pool = build_pool(factory, spec, root_seed, progress)
    return pool_tables(pool, spec, factory(spec.seeds[0]).action_dim)
