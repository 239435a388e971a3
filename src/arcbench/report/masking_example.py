"""The masking filmstrip: one closed-loop episode at k=1 above the same episode at k=6, frames
from its trajectories replayed in the simulator (the replay must reproduce the stored states).

The episode shown is a rescued one (success at k=1, failure at k=6): the one with the largest
k=6 minus k=1 final cost among them. Where a build has none (a smoke build), the episode with
the largest k6 - k1 final-cost difference is shown instead, and the title says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from arcbench.envs.base import Env
from arcbench.infra.errors import ArcbenchError
from arcbench.planning.episodes import replay
from arcbench.report.figures import ENV_NAMES, frame_strips


@dataclass(frozen=True)
class Filmstrip:
    env: str
    seed: int
    episode: int
    rescued: bool
    rows: tuple[tuple[int, bool, float], ...]  # (k, success, final cost) per strip
    steps: tuple[int, ...]
    frames: np.ndarray  # [2, n_frames, size, size, 3]
    goal: np.ndarray  # [size, size, 3]


def pick(episodes: pd.DataFrame, fast: int = 1, slow: int = 6) -> tuple[int, int, bool]:
    """(seed, episode, rescued) of the episode to show."""
    a = episodes[episodes["k"] == fast].set_index(["seed", "episode"])
    b = episodes[episodes["k"] == slow].set_index(["seed", "episode"])
    both = a.join(b, lsuffix="_fast", rsuffix="_slow", how="inner")
    if both.empty:
        raise ArcbenchError(f"no episode ran at both k={fast} and k={slow}")
    both["gap"] = both["final_cost_slow"] - both["final_cost_fast"]
    rescued = both[both["success_fast"] & ~both["success_slow"]]
    chosen = (rescued if len(rescued) else both).sort_values("gap", ascending=False, kind="stable")
    seed, episode = chosen.index[0]
    return int(seed), int(episode), bool(len(rescued))


def build(
    env: Env,
    episodes: pd.DataFrame,
    trajectories: dict[str, np.ndarray],
    n_frames: int,
    size: int,
) -> Filmstrip:
    """The filmstrip of the picked episode, its k=1 and k=6 runs replayed and rendered."""
    seed, episode, rescued = pick(episodes)
    frames, rows = [], []
    for k in (1, 6):
        row = int(
            np.flatnonzero(
                (episodes["seed"] == seed) & (episodes["episode"] == episode) & (episodes["k"] == k)
            )[0]
        )
        meta = episodes.iloc[row]
        states = replay(
            env, np.asarray(meta["start"]), trajectories["actions"][row], tuple(meta["plan_steps"])
        )
        if states.tobytes() != trajectories["states"][row].tobytes():
            raise ArcbenchError(
                f"{env.name} seed {seed} episode {episode} k={k}: the replay does not reproduce "
                "the stored states; the simulator no longer reproduces the episode"
            )
        steps = tuple(int(s) for s in np.linspace(0, len(states) - 1, n_frames).round())
        frames.append(env.render(states[list(steps)], size))
        rows.append((k, bool(meta["success"]), float(meta["final_cost"])))
    goal = env.render(np.asarray(episodes.iloc[row]["goal"])[None], size)[0]
    return Filmstrip(env.name, seed, episode, rescued, tuple(rows), steps, np.stack(frames), goal)


def draw(strip: Filmstrip, model: str) -> Figure:
    """Two rows of frames (k=1 above k=6) and the goal image in the last column."""
    n = strip.frames.shape[1]
    fig = Figure(figsize=(1.6 * (n + 1), 3.9), layout="constrained")
    axes = fig.subplots(2, n + 1)
    labels = [
        f"k={k}\n{'success' if success else 'failure'}\ncost {cost:.3f}"
        for k, success, cost in strip.rows
    ]
    frame_strips(axes, strip.frames, strip.goal, strip.steps, labels)
    what = (
        "a rescued episode" if strip.rescued else "no rescued episode: the largest k6-k1 cost gap"
    )
    name = ENV_NAMES.get(strip.env, strip.env)
    fig.suptitle(f"{name}, seed {strip.seed} episode {strip.episode} ({what}; {model})")
    return fig
