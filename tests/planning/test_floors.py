"""The floor baselines do what they say: the zero action stays put, random actions are uniform
in the action box or the CEM's initial distribution denormalised, every episode its own draw."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from arcbench.envs.pointmaze import PointMazeEnv
from arcbench.envs.wall import WallEnv
from arcbench.models.normalisation import Normalisation
from arcbench.planning.cem import CEMConfig, PlanningError
from arcbench.planning.floors import FLOOR_K, floor_actions, run_floor_study
from arcbench.planning.study import StudySpec, episode_anchor
from arcbench.runtime import rng

STATS = {"action_mean": [0.3] * 10, "action_std": [2.0] * 10, "proprio_mean": [32.0, 32.0],
         "proprio_std": [16.0, 16.0], "frameskip": 5}  # fmt: skip
NORM = Normalisation.from_stats(STATS)


def _spec(env: str, episodes: int = 2) -> StudySpec:
    return StudySpec.from_params(
        {"env": env, "seeds": [100, 101], "episodes": episodes, "sweep_ks": [1], "confirm_ks": [1],
         "steps": 30, "objective": "official_l2",
         "planner": {"iterations": 2, "samples": 8, "elites": 2, "horizon": 6}}
    )  # fmt: skip


def test_the_zero_action_stays_put_on_the_studys_episodes() -> None:
    env = WallEnv()
    done = run_floor_study("zero_action", env, _spec("wall"), NORM, 0)
    assert [(d[0], d[1], d[2]) for d in done] == [
        (s, e, FLOOR_K) for s in (100, 101) for e in range(2)
    ]
    for seed, episode, _, anchor, result in done:
        expected = episode_anchor(env, 0, seed, episode, 30)  # the study's own episode
        assert np.array_equal(anchor.start, expected.start)
        assert (result.actions == 0).all() and result.actions.shape == (30, 2)
        assert (result.states == result.states[0]).all()  # the dot never moves
        assert result.plans == 0 and result.planner_queries == 0 and result.plan_steps == (30,)


def test_random_actions_are_uniform_in_the_action_box() -> None:
    env = PointMazeEnv()
    actions = floor_actions("random_action", env, NORM, 3000, 1.0, rng(0, "floor"))
    low, high = env.action_box
    assert actions.shape == (3000, 2) and actions.min() >= low and actions.max() <= high
    assert abs(actions.mean()) < 0.05 and abs(actions.var() - (high - low) ** 2 / 12) < 0.02
    env.close()


def test_random_actions_without_a_box_are_the_cems_first_samples_denormalised() -> None:
    """Wall has no action box: N(0, var_scale^2) in normalised model actions, then each chunk
    split into its env steps in the env's units (mean 0.3, std 2 here)."""
    env = WallEnv()
    actions = floor_actions("random_action", env, NORM, 30_000, 0.5, rng(0, "floor"))
    assert actions.shape == (30_000, 2)
    assert abs(actions.mean() - 0.3) < 0.03 and abs(actions.std() - 2.0 * 0.5) < 0.03
    noise = rng(0, "floor").standard_normal((6, 1, 10)) * 0.5
    expected = NORM.env_actions(torch.from_numpy(noise)[:, 0].numpy())
    np.testing.assert_array_equal(
        floor_actions("random_action", env, NORM, 30, 0.5, rng(0, "floor")), expected
    )


def test_every_episode_draws_its_own_random_actions() -> None:
    done = run_floor_study("random_action", WallEnv(), _spec("wall"), NORM, 0)
    drawn = {d[4].actions.tobytes() for d in done}
    assert len(drawn) == len(done)
    again = run_floor_study("random_action", WallEnv(), _spec("wall"), NORM, 0)
    assert [d[4].actions.tobytes() for d in again] == [d[4].actions.tobytes() for d in done]


def test_an_unknown_baseline_is_refused() -> None:
    with pytest.raises(PlanningError, match="unknown floor baseline 'sit'"):
        floor_actions("sit", WallEnv(), NORM, 30, 1.0, rng(0))
    assert CEMConfig(iterations=1, samples=2, elites=2, horizon=1).var_scale == 1.0
