"""True costs: every candidate executed in the real simulator from its anchor's start state.

The result (`costs`: terminal state, true cost, success, and the per-anchor usefulness flag) is a
separate artifact from the pool, so that no deployable scorer ever has it among its inputs.
"""

from __future__ import annotations

import contextlib
import multiprocessing
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pyarrow as pa

from arcbench.envs.base import Env
from arcbench.formats import tables


def execute_pool(
    env_factory: Callable[[int], Env],
    anchors: pa.Table,
    candidates: pa.Table,
    tau: float,
    progress: Callable[[int], None] | None = None,
    chunk: int = 8192,
    workers: int = 1,
) -> bytes:
    """Execute every candidate from its anchor's start and compare the terminal to the goal.

    Candidates of anchors that share an env (one pool seed) are executed in pieces of at most
    `chunk` rows: batch-first simulators vectorise over a piece, and progress is reported per
    piece. The numpy simulators pay a fixed cost per step and call, so a piece is large (8192
    rows of 31 states are a few MB). With `workers` > 1 the pieces (at least four per worker,
    for balance) run in that many forked processes, each building its own env per seed: the
    simulators step one candidate at a time on one core (pymunk, MetaWorld's MuJoCo), so the
    job's cores would otherwise sit idle. Every candidate starts from its restored start
    state, so the bytes do not depend on the split (tested against one process).
    """
    horizon = int(candidates.schema.metadata[b"horizon"])
    action_dim = int(candidates.schema.metadata[b"action_dim"])
    seeds = anchors.column("seed").to_numpy()
    starts = tables.list_column(anchors, "start")
    goals = tables.list_column(anchors, "goal")

    cand_anchor = candidates.column("anchor_id").to_numpy()
    actions = tables.list_column(candidates, "actions").reshape(
        len(cand_anchor), horizon, action_dim
    )
    rows = tables.anchor_rows(anchors, candidates)
    pieces = _pieces(
        seeds[rows], chunk if workers <= 1 else min(chunk, -(-len(rows) // (4 * workers)))
    )
    tasks = ((seed, starts[rows[i]], actions[i], goals[rows[i]]) for seed, i in pieces)
    terminal = np.empty((len(cand_anchor), starts.shape[1]))
    cost = np.empty(len(cand_anchor))
    success = np.empty(len(cand_anchor), dtype=bool)
    with _executor(env_factory, workers) as run:
        for (_, idx), (t, c, ok) in zip(pieces, run(tasks), strict=True):
            terminal[idx], cost[idx], success[idx] = t, c, ok
            if progress is not None:
                progress(len(idx))
    useful = tables.spread_exceeds(rows, len(starts), cost, tau)
    return tables.to_bytes(
        "costs",
        {
            "anchor_id": cand_anchor,
            "cand_id": candidates.column("cand_id").to_numpy(),
            "terminal": terminal,
            "true_cost": cost,
            "success": success,
            "useful": useful,
        },
    )


def _pieces(cand_seeds: np.ndarray, size: int) -> list[tuple[int, np.ndarray]]:
    """The candidates' rows cut into pieces of at most `size`, each within one pool seed."""
    return [
        (int(seed), members[lo : lo + size])
        for seed in np.unique(cand_seeds)
        for members in [np.flatnonzero(cand_seeds == seed)]
        for lo in range(0, len(members), max(1, size))
    ]


Task = tuple[int, np.ndarray, np.ndarray, np.ndarray]  # seed, starts, actions, goals
Outcome = tuple[np.ndarray, np.ndarray, np.ndarray]  # terminal, true cost, success

_ENVS: dict[int, Env] = {}  # a worker's envs by pool seed, built on first use
_FACTORY: Callable[[int], Env] | None = None


def _execute(task: Task) -> Outcome:
    """One piece: roll the candidates out from their starts and score the terminals."""
    seed, start, acts, goal = task
    if seed not in _ENVS:
        assert _FACTORY is not None
        _ENVS[seed] = _FACTORY(seed)
    env = _ENVS[seed]
    terminal = env.rollout(start, acts)[:, -1]
    return terminal, env.true_cost(terminal, goal), env.success(terminal, goal)


@contextlib.contextmanager
def _executor(
    factory: Callable[[int], Env], workers: int
) -> Iterator[Callable[[Iterable[Task]], Iterator[Outcome]]]:
    """Runs pieces in order, in this process or in `workers` forked ones (fork: the env
    factory is a closure and need not pickle; the costs job runs no torch, so no thread pool
    is forked half-way). A worker that dies (a simulator crash) raises `BrokenProcessPool`
    here instead of leaving the job waiting for its piece. The envs live only as long as the
    call, so two pools never share one."""
    global _FACTORY
    _FACTORY = factory
    _ENVS.clear()
    try:
        if workers <= 1:
            yield lambda tasks: map(_execute, tasks)
        else:
            pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"))
            try:
                yield lambda tasks: pool.map(_execute, tasks)
            finally:
                pool.shutdown(cancel_futures=True)  # a failed piece cancels the rest
    finally:
        _FACTORY = None
        _ENVS.clear()
