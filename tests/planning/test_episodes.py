"""Closed-loop episodes on the real Wall simulator with a tiny world model: the horizon shrinks
at the episode end, k chunks are executed per plan, reruns are identical, replays exact."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from tiny import tiny_model

from arcbench.envs.wall import WallEnv
from arcbench.planning.cem import CEMConfig, PlanningError
from arcbench.planning.episodes import (
    EpisodePast,
    execute_episode,
    noise_seed,
    replay,
    run_episode,
)
from arcbench.runtime import rng

CONFIG = CEMConfig(iterations=2, samples=8, elites=3, horizon=4)


@pytest.fixture(scope="module")
def setup() -> tuple:
    env = WallEnv()
    return tiny_model(), env, env.sample_anchor(rng(0, "episodes", 0), "test")


@pytest.mark.parametrize(("k", "plan_steps"), [(4, (20, 10)), (1, (5,) * 6), (3, (15, 15))])
def test_horizon_shrinks_and_k_chunks_are_executed(setup, k: int, plan_steps: tuple) -> None:
    model, env, anchor = setup
    episode = run_episode(model, env, anchor, k, CONFIG, 30, "official_l2", seed=0, episode=0)
    assert episode.plan_steps == plan_steps and episode.plans == len(plan_steps)
    assert episode.states.shape == (31, 2) and episode.actions.shape == (30, 2)
    assert episode.planner_queries == len(plan_steps) * 2 * 8
    goal = np.asarray(anchor.goal)[None]
    assert episode.success == bool(env.success(episode.states[-1:], goal)[0])


def test_same_seed_same_episode_and_the_replay_is_exact(setup) -> None:
    model, env, anchor = setup
    one = run_episode(model, env, anchor, 2, CONFIG, 30, "official_l2", seed=1, episode=4)
    two = run_episode(model, env, anchor, 2, CONFIG, 30, "official_l2", seed=1, episode=4)
    assert one.states.tobytes() == two.states.tobytes()
    assert one.actions.tobytes() == two.actions.tobytes()
    other = run_episode(model, env, anchor, 2, CONFIG, 30, "official_l2", seed=1, episode=5)
    assert other.actions.tobytes() != one.actions.tobytes()  # another episode, other noise
    again = replay(env, anchor.start, one.actions, one.plan_steps)
    assert again.tobytes() == one.states.tobytes()
    assert noise_seed(1, 4, 0) != noise_seed(1, 4, 1)


def test_k_beyond_the_horizon_is_refused(setup) -> None:
    model, env, anchor = setup
    with pytest.raises(PlanningError, match=r"wall episode 2 .*k=5.*horizon 4"):
        run_episode(model, env, anchor, 5, CONFIG, 30, "official_l2", seed=0, episode=2)


class RecordingCost:
    """A cost that plans nothing useful and keeps what each plan observed."""

    def __init__(self) -> None:
        self.seen: list[tuple[np.ndarray, EpisodePast]] = []

    def observe(self, state: np.ndarray, past: EpisodePast | None = None) -> None:
        assert past is not None
        self.seen.append((np.array(state), past))

    def __call__(self, actions: torch.Tensor) -> torch.Tensor:
        return actions.pow(2).sum(dim=(0, 2))


def test_each_plan_observes_the_executed_past(setup) -> None:
    model, env, anchor = setup
    cost = RecordingCost()
    episode = execute_episode(model, env, anchor, 2, CONFIG, 30, cost, seed=0, episode=0)
    assert episode.plan_steps == (10, 10, 10)
    chunks = episode.actions.reshape(6, 5, 2)
    for plan, (state, past) in enumerate(cost.seen):
        done = 2 * plan  # chunks executed before this plan
        assert state.tobytes() == episode.states[5 * done].tobytes()
        assert past.states.tobytes() == episode.states[0 : 5 * done : 5].tobytes()
        assert past.chunks.tobytes() == chunks[:done].tobytes()
    assert len(cost.seen[0][1].states) == 0  # the first plan has no past
    last = cost.seen[2][1].last(3)  # the three most recent of its four chunks
    assert last.states.tobytes() == episode.states[5:20:5].tobytes()
    assert last.chunks.tobytes() == chunks[1:4].tobytes()
