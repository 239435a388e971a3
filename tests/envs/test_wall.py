"""DotWall: the reference's crossing rules on hand-made moves, rendering, cost and success."""

from __future__ import annotations

import numpy as np
import pytest

from arcbench.envs.wall import WallEnv, wall_mask, wall_step

# (position, action, expected next position); the env moves by 2 * action.
CASES = [
    # blocked by the wall's left face outside the door: placed at the crossing, pushed back
    # 0.5 px, and (the reference's ones(2) * 0.5) shifted +0.5 px along y
    ((20.0, 10.0), (5.0, 0.0), (28.5, 10.5)),
    # through the door: free
    ((20.0, 30.0), (5.0, 0.0), (30.0, 30.0)),
    # inside the door passage, moving within it: free
    ((30.0, 30.0), (0.0, 1.0), (30.0, 32.0)),
    # leaving the passage through its top edge inside the wall band: stopped below the edge
    ((30.0, 33.0), (0.5, 1.0), (31.0, 33.5)),
    # leaving it through the bottom edge: stopped above the edge
    ((31.0, 27.0), (0.0, -1.0), (31.5, 26.5)),
    # blocked by the bottom border line y = 60
    ((50.0, 58.0), (0.0, 1.5), (50.5, 59.5)),
    # blocked by the left border line x = 4
    ((6.0, 40.0), (-1.5, 0.0), (4.5, 40.5)),
    # blocked by the right face from the right room
    ((40.0, 50.0), (-3.0, 0.0), (35.5, 50.5)),
    # a free move
    ((10.0, 10.0), (1.0, -0.5), (12.0, 9.0)),
]


@pytest.mark.parametrize(("pos", "action", "expected"), CASES)
def test_crossing_rules(pos, action, expected) -> None:
    out = wall_step(np.array([pos]), np.array([action]))
    np.testing.assert_allclose(out[0], expected, atol=1e-12)


def test_batch_equals_single_steps() -> None:
    pos = np.array([c[0] for c in CASES])
    act = np.array([c[1] for c in CASES])
    batch = wall_step(pos, act)
    single = np.stack([wall_step(p[None], a[None])[0] for p, a in zip(pos, act, strict=True)])
    np.testing.assert_array_equal(batch, single)


def test_random_walks_never_cross_a_wall_outside_the_door() -> None:
    env = WallEnv()
    rng = np.random.default_rng(0)
    starts = np.column_stack([rng.uniform(8, 25, 200), rng.uniform(8, 56, 200)])
    states = env.rollout(starts, rng.normal(0, 1.0, size=(200, 60, 2)))
    xs, ys = states[..., 0], states[..., 1]
    assert np.all((xs > 4) & (xs < 60) & (ys > 4) & (ys < 60))
    in_band = (xs > 29) & (xs < 35)
    assert np.all((ys[in_band] >= 26) & (ys[in_band] <= 34))


def test_anchors_start_and_goal_in_opposite_rooms() -> None:
    env = WallEnv()
    rng = np.random.default_rng(1)
    for _ in range(50):
        anchor = env.sample_anchor(rng, "test")
        assert (anchor.start[0] < 29) != (anchor.goal[0] < 29)
        assert 7.4 <= anchor.start[1] <= 56.6 and 7.4 <= anchor.goal[1] <= 56.6


def test_cost_success_and_render() -> None:
    env = WallEnv()
    goal = np.array([[40.0, 40.0]])
    assert env.success(np.array([[44.4, 40.0]]), goal)[0]
    assert not env.success(np.array([[44.6, 40.0]]), goal)[0]
    np.testing.assert_allclose(env.true_cost(np.array([[40.0, 8.0]]), goal), [0.5])
    img = env.render(np.array([[20.0, 20.0]]), 65)[0]
    assert img.shape == (65, 65, 3) and img.dtype == np.uint8
    assert tuple(img[20, 20]) == (255, 0, 0)  # the dot's peak (row = y, column = x)
    assert np.all(img[wall_mask()] == 0)
    assert tuple(img[30, 32]) == (255, 255, 255)  # the door is open
    assert env.render(np.array([[20.0, 20.0]]), 64).shape == (1, 64, 64, 3)
