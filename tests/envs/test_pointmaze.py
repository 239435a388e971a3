"""PointMaze on MuJoCo: exact replay, the D4RL step rules, walls, success."""

from __future__ import annotations

import numpy as np
import pytest

from arcbench.envs.pointmaze import PointMazeEnv, in_u_maze


@pytest.fixture(scope="module")
def env() -> PointMazeEnv:
    env = PointMazeEnv()
    yield env
    env.close()


def test_replay_is_exact_and_steps_compose(env: PointMazeEnv) -> None:
    rng = np.random.default_rng(0)
    anchor = env.sample_anchor(rng, "test")
    starts = np.repeat(anchor.start[None], 8, axis=0)
    actions = rng.uniform(-1, 1, size=(8, 30, 2))
    first = env.rollout(starts, actions)
    np.testing.assert_array_equal(first, env.rollout(starts, actions))
    # restoring a mid-rollout state and continuing gives the same trajectory
    np.testing.assert_array_equal(env.rollout(first[:, 10], actions[:, 10:])[:, -1], first[:, -1])


def test_velocity_is_clipped_before_each_step_and_actions_clipped(env: PointMazeEnv) -> None:
    start = np.array([[0.8, 0.8, 50.0, 0.0]])  # a velocity far above the clip
    one = env.rollout(start, np.zeros((1, 1, 2)))
    clipped = env.rollout(np.array([[0.8, 0.8, 5.0, 0.0]]), np.zeros((1, 1, 2)))
    np.testing.assert_allclose(one, np.concatenate([start[:, None], clipped[:, 1:]], axis=1))
    big = env.rollout(start * [1, 1, 0, 0], np.full((1, 1, 2), 10.0))
    unit = env.rollout(start * [1, 1, 0, 0], np.full((1, 1, 2), 1.0))
    np.testing.assert_array_equal(big[:, 1:], unit[:, 1:])


def test_walls_keep_the_particle_in_free_space(env: PointMazeEnv) -> None:
    rng = np.random.default_rng(1)
    starts = np.column_stack(
        [rng.uniform(0.5, 1.0, 64), rng.uniform(0.5, 3.0, 64), np.zeros((64, 2))]
    )
    states = env.rollout(starts, rng.uniform(-1, 1, size=(64, 60, 2)))
    x, y = states[..., 0], states[..., 1]
    # free cells span qpos [0.3, 3.3] on both axes; the sphere (r 0.1) keeps off the walls
    assert x.min() > 0.3 and x.max() < 3.3 and y.min() > 0.3 and y.max() < 3.3
    # never inside the middle wall block (qpos x in (1.3, 2.3) needs y beyond the wall at y < 2.3)
    inside_wall = (x > 1.4) & (x < 2.2) & (y < 2.2)
    assert not inside_wall.any()


def test_anchor_sampling_and_success(env: PointMazeEnv) -> None:
    rng = np.random.default_rng(2)
    for _ in range(30):
        anchor = env.sample_anchor(rng, "val")
        assert in_u_maze(anchor.start[:2]) and in_u_maze(anchor.goal[:2])
        assert np.all(np.abs(anchor.start[2:]) <= 5.23)
    goal = np.array([[1.0, 1.0, 0.0, 0.0]])
    assert env.success(np.array([[1.49, 1.0, 3.0, 3.0]]), goal)[0]
    assert not env.success(np.array([[1.51, 1.0, 0.0, 0.0]]), goal)[0]
    np.testing.assert_allclose(env.true_cost(np.array([[4.0, 5.0, 9.0, 9.0]]), goal), [5.0])


def test_render_is_top_down_rgb(env: PointMazeEnv) -> None:
    images = env.render(np.array([[0.6, 0.6, 0, 0], [2.9, 0.6, 0, 0]]), 64)
    assert images.shape == (2, 64, 64, 3) and images.dtype == np.uint8
    assert not np.array_equal(images[0], images[1])  # the particle moved in the picture
