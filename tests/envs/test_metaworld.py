"""MetaWorld reach-wall: exact restore, MetaWorld's own success flag, rendering."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from arcbench.envs.metaworld import MetaWorldEnv


@pytest.fixture(scope="module")
def env() -> MetaWorldEnv:
    env = MetaWorldEnv()
    yield env
    env.close()


def test_restore_is_exact_including_mid_rollout(env: MetaWorldEnv) -> None:
    rng = np.random.default_rng(0)
    anchor = env.sample_anchor(rng, "test")
    starts = np.repeat(anchor.start[None], 6, axis=0)
    actions = rng.uniform(-1, 1, size=(6, 30, 4))
    first = env.rollout(starts, actions)
    np.testing.assert_array_equal(first, env.rollout(starts, actions))
    np.testing.assert_array_equal(env.rollout(first[:, 12], actions[:, 12:])[:, -1], first[:, -1])
    replay = env.rollout(anchor.start[None], anchor.goal_actions[None])[0, -1]
    np.testing.assert_array_equal(replay, anchor.goal)


def test_qpos_qvel_restore_is_not_enough(env: MetaWorldEnv) -> None:
    """Why the state vector holds the full integration state: MetaWorld's own set_env_state
    misses the mocap target, and a replay from it diverges."""
    rng = np.random.default_rng(1)
    anchor = env.sample_anchor(rng, "test")
    actions = rng.uniform(-1, 1, size=(1, 20, 4))
    exact = env.rollout(anchor.start[None], actions)[0, -1]
    env.set_state(anchor.start)
    qpos, qvel = env.data.qpos.copy(), env.data.qvel.copy()
    env.env.step(np.array([1.0, 1.0, 1.0, 0.0]))  # disturb, then restore qpos/qvel only
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env.env.set_env_state((qpos, qvel))
        for action in actions[0]:
            env.env.step(action)
    assert np.abs(env.tcp(env.get_state()[None]) - env.tcp(exact[None])).max() > 1e-4


def test_success_is_metaworlds_own_flag(env: MetaWorldEnv) -> None:
    rng = np.random.default_rng(2)
    anchor = env.sample_anchor(rng, "test")
    actions = env.expert(anchor.start, 60, rng, noise=0.0)
    env.set_state(anchor.start)
    flags = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for action in actions:
            *_, info = env.env.step(action)
            flags.append(bool(info["success"]))
    states = env.rollout(anchor.start[None], actions[None])[0, 1:]
    assert env.success(states, states).tolist() == flags
    assert env.true_cost(anchor.goal[None], anchor.goal[None])[0] == 0.0


def test_episode_goal_is_the_experts_state_after_the_episode(env: MetaWorldEnv) -> None:
    """The official mw-reach-wall route: the goal is where the noiseless scripted expert is
    after the episode's 100 env steps from the same start (and it succeeds there)."""
    anchor = env.episode_anchor(np.random.default_rng(4), 100)
    assert anchor.goal_actions is not None and anchor.goal_actions.shape == (100, 4)
    again = env.expert(anchor.start, 100, np.random.default_rng(0), noise=0.0)
    np.testing.assert_array_equal(again, anchor.goal_actions)
    replayed = env.rollout(anchor.start[None], again[None])[0, -1]
    assert replayed.tobytes() == anchor.goal.tobytes()
    assert env.success(anchor.goal[None], anchor.goal[None])[0]


def test_render(env: MetaWorldEnv) -> None:
    rng = np.random.default_rng(3)
    anchor = env.sample_anchor(rng, "test")
    images = env.render(np.stack([anchor.start, anchor.goal]), 64)
    assert images.shape == (2, 64, 64, 3) and images.dtype == np.uint8
    assert not np.array_equal(images[0], images[1])
