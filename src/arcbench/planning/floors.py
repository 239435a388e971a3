"""Floor baselines of the closed loop: what an episode reaches with no model and no planning.

A success rate means little without its floor: on an env where doing nothing, or acting at
random, already reaches the goal, a planner's k=1 success is not evidence that its model plans.
Each baseline runs on the study's own episodes (same starts and goals, `episode_anchor`) and
executes one open-loop action sequence of the episode's length:

- `zero_action`: every env action zero (for the relative-action envs, staying put);
- `random_action`: uniform in the env's action box where it has one (PointMaze, MetaWorld);
  else the CEM's initial sampling distribution, N(0, var_scale^2) in normalised model actions,
  denormalised with the dataset's statistics (Push-T, Wall).

They do not depend on k, so they are floor rows of the closed-loop tables, not pairs; their
episodes table has k = 0 ("no replanning") and no planner queries.
"""

from __future__ import annotations

import numpy as np
import torch

from arcbench import runtime
from arcbench.envs.base import Anchor, Env
from arcbench.models.normalisation import Normalisation
from arcbench.planning.cem import PlanningError
from arcbench.planning.episodes import Episode, executed_actions
from arcbench.planning.params import FLOOR_BASELINES
from arcbench.planning.study import Done, StudySpec, episode_anchor

FLOOR_K = 0  # the k of a floor's rows: it never replans


def floor_actions(
    baseline: str,
    env: Env,
    norm: Normalisation,
    steps: int,
    var_scale: float,
    rng: np.random.Generator,
) -> np.ndarray:
    """The env actions [steps, a] of one floor episode (the rng is the episode's own)."""
    if baseline == "zero_action":
        return np.zeros((steps, env.action_dim))
    if baseline != "random_action":
        raise PlanningError(
            f"unknown floor baseline '{baseline}'; expected one of {FLOOR_BASELINES}"
        )
    if env.action_box is not None:
        return rng.uniform(*env.action_box, size=(steps, env.action_dim))
    chunks = steps // env.frameskip
    noise = rng.standard_normal((chunks, 1, env.action_dim * env.frameskip)) * var_scale
    return executed_actions(norm, env, torch.from_numpy(noise))[0]


def run_floor(
    baseline: str,
    env: Env,
    anchor: Anchor,
    norm: Normalisation,
    steps: int,
    var_scale: float,
    rng: np.random.Generator,
) -> Episode:
    """One floor episode, executed open-loop from the anchor's start."""
    actions = floor_actions(baseline, env, norm, steps, var_scale, rng)
    start = np.asarray(anchor.start, dtype=np.float64)
    states = env.rollout(start[None], actions[None])[0]
    final, goal = states[-1][None], np.asarray(anchor.goal, dtype=np.float64)[None]
    return Episode(
        states=states,
        actions=actions,
        plan_steps=(steps,),
        success=bool(env.success(final, goal)[0]),
        final_cost=float(env.true_cost(final, goal)[0]),
        plans=0,
        planner_queries=0,
    )


def run_floor_study(
    baseline: str, env: Env, spec: StudySpec, norm: Normalisation, root_seed: int
) -> Done:
    """The baseline on every episode of the study (every seed, every episode), k = FLOOR_K."""
    done = []
    for seed in spec.seeds:
        for episode in range(spec.episodes):
            anchor = episode_anchor(env, root_seed, seed, episode, spec.steps)
            rng = runtime.rng(root_seed, env.name, "floor", baseline, seed, episode)
            result = run_floor(baseline, env, anchor, norm, spec.steps, spec.planner.var_scale, rng)
            done.append((seed, episode, FLOOR_K, anchor, result))
    return done
