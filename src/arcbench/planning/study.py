"""A closed-loop study: which episodes run (paired across k), running them, and their tables.

The design is paired: episode i of a seed has one start, goal and noise stream for every k.
The first seed runs the sweep (`sweep_ks`), the others the confirmation (`confirm_ks`); the
single-seed sweep is the first seed of the confirmation, so no episode runs twice. Each seed
is a job of its own (`StudySpec.for_seed`; `arcbench.planning.shards` merges them), so that a
cluster runs a study's seeds side by side. Starts and
goals come from each env's `sample_anchor` on the episode seeds, which must be disjoint from
the seeds of the env's candidate pools.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from arcbench import runtime
from arcbench.envs.base import Anchor, Env
from arcbench.formats import arrays, tables
from arcbench.infra.resume import Resume, kept_or_run
from arcbench.models.world_model import WorldModel
from arcbench.planning.cem import CEMConfig, PlanningError
from arcbench.planning.episodes import Episode, replay, run_episode


@dataclass(frozen=True)
class StudySpec:
    """One env's closed-loop study at the configured scale (plain params of the rule)."""

    env: str
    seeds: tuple[int, ...]
    episodes: int
    sweep_ks: tuple[int, ...]
    confirm_ks: tuple[int, ...]
    steps: int
    objective: str
    planner: CEMConfig

    @classmethod
    def from_params(cls, params: dict[str, Any]) -> StudySpec:
        return cls(
            env=params["env"],
            seeds=tuple(params["seeds"]),
            episodes=int(params["episodes"]),
            sweep_ks=tuple(params["sweep_ks"]),
            confirm_ks=tuple(params["confirm_ks"]),
            steps=int(params["steps"]),
            objective=params["objective"],
            planner=CEMConfig(**params["planner"]),
        )

    def for_seed(self, seed: int) -> StudySpec:
        """The study's share of one episode seed (one job of the DAG): its runs are exactly the
        whole study's runs of that seed, so that the shards' episodes, merged, are the whole
        study's bytes (an episode depends only on its seed, episode and k)."""
        if seed not in self.seeds:
            raise PlanningError(f"{self.env}: seed {seed} is not one of the study's {self.seeds}")
        ks = self.sweep_ks if seed == self.seeds[0] else self.confirm_ks
        return dataclasses.replace(self, seeds=(seed,), sweep_ks=ks, confirm_ks=ks)

    def runs(self) -> list[tuple[int, int, int]]:
        """(seed, episode, k) of every episode, in the order they run."""
        return [
            (seed, episode, k)
            for i, seed in enumerate(self.seeds)
            for episode in range(self.episodes)
            for k in (self.sweep_ks if i == 0 else self.confirm_ks)
        ]


def check_disjoint(
    env: str, episode_seeds: tuple[int, ...], pool_seeds: dict[str, list[int]]
) -> None:
    """Episode seeds that overlap a pool's seeds are refused, naming the split and seeds."""
    for split, seeds in sorted(pool_seeds.items()):
        shared = sorted(set(episode_seeds) & set(seeds))
        if shared:
            raise PlanningError(
                f"{env}: closed-loop episode seeds {list(episode_seeds)} overlap the '{split}' "
                f"pool's seeds {seeds} (shared {shared}); episodes need a split of their own"
            )


def episode_anchor(env: Env, root_seed: int, seed: int, episode: int, steps: int) -> Anchor:
    """Start and goal of episode `episode` of episode seed `seed`, fixed before anything runs."""
    return env.episode_anchor(runtime.rng(root_seed, env.name, "episodes", seed, episode), steps)


def run_study(
    model: WorldModel,
    env: Env,
    spec: StudySpec,
    root_seed: int,
    progress: Callable[[int], object] | None = None,
    resume: Resume | None = None,
) -> list[tuple[int, int, int, Anchor, Episode]]:
    """Every episode of the study as (seed, episode, k, anchor, result). With `resume`, each
    episode is kept as it finishes and one an earlier, stopped run of the job kept is read back
    instead of run again: an episode depends on nothing but its own seed, episode and k."""
    anchors = {
        (seed, i): episode_anchor(env, root_seed, seed, i, spec.steps)
        for seed in spec.seeds
        for i in range(spec.episodes)
    }
    kept_before = resume.kept() if resume is not None else 0
    if kept_before:
        print(f"resuming: {kept_before} of {len(spec.runs())} episodes kept in {resume.folder}")
    done = []
    for seed, episode, k in spec.runs():
        anchor, unit = anchors[(seed, episode)], f"seed{seed}_episode{episode}_k{k}"
        result = kept_or_run(
            resume, unit, Episode.as_arrays, Episode.from_arrays, run_episode,
            model, env, anchor, k, spec.planner, spec.steps, spec.objective, seed, episode,
        )  # fmt: skip
        done.append((seed, episode, k, anchor, result))
        if progress is not None:
            progress(1)
    return done


Done = list[tuple[int, int, int, Anchor, Episode]]  # (seed, episode, k, anchor, result)


def episode_columns(env: str, model: str, done: Done) -> dict[str, list]:
    """The columns of the `episodes` schema for episodes in row order (sorted by seed,
    episode, k); the closed-loop gap's table adds its own to them."""
    return {
        "env": [env] * len(done),
        "model": [model] * len(done),
        "seed": [d[0] for d in done],
        "episode": [d[1] for d in done],
        "k": [d[2] for d in done],
        "success": [d[4].success for d in done],
        "final_cost": [d[4].final_cost for d in done],
        "plans": [d[4].plans for d in done],
        "planner_queries": [d[4].planner_queries for d in done],
        "start": [d[3].start for d in done],
        "goal": [d[3].goal for d in done],
        "plan_steps": [list(d[4].plan_steps) for d in done],
    }


def trajectory_bytes(done: Done) -> bytes:
    """The executed trajectories (`states` [rows, T + 1, S], `actions` [rows, T, a]) in the
    episodes table's row order."""
    return arrays.npz_bytes(
        {
            "states": np.stack([d[4].states for d in done]),
            "actions": np.stack([d[4].actions for d in done]),
        }
    )


def episode_tables(env: str, model: str, done: Done) -> tuple[bytes, bytes]:
    """The episodes table (declared schema, sorted by seed, episode, k) and its trajectories."""
    done = sorted(done, key=lambda row: row[:3])
    table = tables.to_bytes(
        "episodes",
        episode_columns(env, model, done),
        metadata={"scorer_class": "deployable", "model_name": model},
    )
    return table, trajectory_bytes(done)


def replay_stored(env: Env, episodes: Any, trajectories: dict[str, np.ndarray]) -> list[str]:
    """Re-execute every stored episode (the episodes table and its trajectories) from its
    start, plan by plan as it ran; a line per episode whose states differ in any bit."""
    bad = []
    for row, (seed, episode, k, start, steps) in enumerate(
        zip(
            *(
                episodes.column(c).to_pylist()
                for c in ("seed", "episode", "k", "start", "plan_steps")
            ),
            strict=True,
        )
    ):
        states = replay(env, np.asarray(start), trajectories["actions"][row], tuple(steps))
        if states.tobytes() != trajectories["states"][row].tobytes():
            worst = float(np.abs(states - trajectories["states"][row]).max())
            bad.append(f"seed {seed} episode {episode} k={k}: replay differs (max {worst:g})")
    return bad
