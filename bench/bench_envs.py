"""True-cost execution throughput per env (env steps/s) against the raw simulator step loop of
the same model in the same run: one `mujoco.rollout` call over the pool's own candidates for
PointMaze, the numpy step over them for Wall, `space.step` with the PD update for Push-T,
MetaWorld's own `step`, and for the grids the step loop plus scipy's breadth-first search from
every goal (the true cost is a geodesic).
"""

from __future__ import annotations

import io
import time
import warnings
from collections.abc import Callable

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from arcbench import runtime
from arcbench.envs.mazes import clear_search_caches as bfs_graph_cache_clear
from arcbench.envs.registry import env_factory, make_env
from arcbench.formats import tables
from arcbench.infra.config import load_yaml
from arcbench.pools.candidates import PoolSpec, make_pool
from arcbench.pools.execution import execute_pool
from bench.timing import best_rates

SETTINGS = {"grid_k": 4}
ANCHORS = {"pointmaze": 64, "wall": 64, "pusht": 4, "metaworld": 4, "umaze": 64, "fourrooms": 32}


HORIZON = 30


def _pool(env_name: str) -> tuple[pa.Table, pa.Table]:
    """The benchmarked pool (anchors, candidates), one seed, the config's families."""
    families = tuple(load_yaml("config.yaml")["envs"]["families"][env_name].items())
    spec = PoolSpec(env_name, "test", (0,), ANCHORS[env_name], families, HORIZON)
    anchors, cands = (pq.read_table(io.BytesIO(b)) for b in make_pool(spec, 0, SETTINGS))
    return anchors, cands


def _ours(env_name: str, anchors: pa.Table, cands: pa.Table) -> Callable[[], float]:
    """A timer of `execute_pool` on the pool: each call builds a fresh env outside the clock
    (construction is not execution; a fresh env has no searches cached, so the grids search
    their goals cold), then returns the env steps/s of one execution."""

    def once() -> float:
        factory = env_factory(env_name, SETTINGS)
        factory(0)
        bfs_graph_cache_clear()
        start = time.perf_counter()
        execute_pool(factory, anchors, cands, tau=0.0)
        return cands.num_rows * HORIZON / (time.perf_counter() - start)

    return once


def _starts_and_actions(anchors: pa.Table, cands: pa.Table) -> tuple[np.ndarray, np.ndarray]:
    """Every candidate's start state and actions [N, horizon, A], as the pool holds them."""
    starts = tables.list_column(anchors, "start")[tables.anchor_rows(anchors, cands)]
    actions = tables.list_column(cands, "actions")
    return starts, actions.reshape(len(starts), HORIZON, -1)


def _raw(env_name: str, anchors: pa.Table, cands: pa.Table) -> float:
    """Env steps/s of the bare simulator loop with no restore and no bookkeeping; where the
    loop is batch-first, over the pool's own starts and actions (PointMaze's physics costs
    more where a candidate slides along a wall than where random controls meet none)."""
    rng = runtime.rng(0, "bench", env_name)
    env = make_env(env_name, SETTINGS)
    if env_name == "pointmaze":
        import mujoco
        from mujoco import rollout

        from arcbench.envs.pointmaze import SUBSTEPS

        starts, actions = _starts_and_actions(anchors, cands)
        state = env._full_state(starts)
        control = np.repeat(np.clip(actions, -1.0, 1.0), SUBSTEPS, axis=1)
        start = time.perf_counter()
        rollout.rollout(env.model, mujoco.MjData(env.model), state, control)
        return actions.shape[0] * HORIZON / (time.perf_counter() - start)
    if env_name == "wall":
        starts, actions = _starts_and_actions(anchors, cands)
        start = time.perf_counter()
        env.rollout(starts, actions)
        return actions.shape[0] * HORIZON / (time.perf_counter() - start)
    if env_name in ("umaze", "fourrooms"):
        return _raw_grid(env, rng)
    if env_name == "pusht":
        import pymunk

        from arcbench.envs.pusht import DT, K_P, K_V, SUBSTEPS, Sim

        sim = Sim(env.sample_anchor(rng, "test").start)
        steps = 2000
        start = time.perf_counter()
        for _ in range(steps):
            target = sim.agent.position + pymunk.Vec2d(rng.normal(0, 20.0), rng.normal(0, 20.0))
            for _ in range(SUBSTEPS):
                sim.agent.velocity += (
                    K_P * (target - sim.agent.position) - K_V * sim.agent.velocity
                ) * DT
                sim.space.step(DT)
        return steps / (time.perf_counter() - start)
    if env_name == "metaworld":
        steps = 2000
        raw = env.env  # type: ignore[attr-defined]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            raw.reset()
            actions = rng.uniform(-1, 1, size=(steps, 4))
            start = time.perf_counter()
            for action in actions:
                if raw.curr_path_length >= raw.max_path_length - 1:
                    raw.reset()
                raw.step(action)
        return steps / (time.perf_counter() - start)
    raise ValueError(env_name)


def _raw_grid(env, rng: np.random.Generator) -> float:
    """The least a grid's true costs take: the bare step loop over the pool's candidates, one
    breadth-first search per goal done by scipy directly (the layout's graph built once), the
    gather of each terminal's distance and the costs written as parquet. A grid step is a few
    array ops, so here the output table is no longer negligible beside the steps."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import shortest_path

    families = load_yaml("config.yaml")["envs"]["families"][env.name]
    n_anchors, per_anchor, steps = ANCHORS[env.name], sum(families.values()), 30
    anchors = [env.sample_anchor(rng, "test") for _ in range(n_anchors)]
    states = np.repeat(np.stack([a.start for a in anchors]), per_anchor, axis=0)
    actions = np.tile([0.0, 1.0], (len(states), steps, 1))
    free = env.free
    start = time.perf_counter()
    node = np.cumsum(free.ravel()).reshape(free.shape) - 1
    right, down = free[:, :-1] & free[:, 1:], free[:-1] & free[1:]
    rows = np.concatenate([node[:, :-1][right], node[:-1][down]])
    cols = np.concatenate([node[:, 1:][right], node[1:][down]])
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(free.sum(),) * 2).tocsr()
    goals = [node[int(a.goal[0]), int(a.goal[1])] for a in anchors]
    moves = shortest_path(graph, directed=False, unweighted=True, indices=goals)
    terminal = env.rollout(states, actions)[:, -1].astype(int)
    cost = moves[np.repeat(np.arange(n_anchors), per_anchor), node[terminal[:, 0], terminal[:, 1]]]
    table = pa.table({"terminal": pa.array(list(terminal.astype(float))), "true_cost": cost})
    pq.write_table(table, io.BytesIO(), compression="zstd")
    return len(states) * steps / (time.perf_counter() - start)


# One timing is noise on this VM: the numpy envs' pools execute in milliseconds (the same U-maze
# execution measured 1.9 to 6.3 ms minutes apart), and a single timing of the others gave
# PointMaze 0.72 and 0.99 of the raw limit minutes apart, MetaWorld 1.69 (its raw loop caught in
# a slow spell). Both sides are timed alternately for at least this many seconds each and the
# best of each is kept (bench.timing).
SECONDS = {"pointmaze": 3.0, "wall": 2.0, "pusht": 4.0, "metaworld": 4.0}
SECONDS |= {"umaze": 2.0, "fourrooms": 2.0}


def run() -> list[tuple[str, str, float, float, str]]:
    rows = []
    for env_name in ANCHORS:
        seconds = 2 * SECONDS[env_name]
        pool = _pool(env_name)
        raw, ours = best_rates(
            [lambda env_name=env_name, pool=pool: _raw(env_name, *pool), _ours(env_name, *pool)],
            seconds,
            at_least=1,
            warm_up=False,  # nothing to warm: each call builds its env anew
        )
        note = "vs raw step loop"
        if env_name in ("umaze", "fourrooms"):
            note += " + scipy's BFS per goal + the costs' parquet"
        rows.append((f"true-cost execution: {env_name}", "env steps/s", ours, raw, note))
    return rows
