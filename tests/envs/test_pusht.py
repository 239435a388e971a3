"""Push-T on pymunk: rebuild-vs-rebuild exactness, a mid-rollout restore within tolerance,
the official thresholds, the cost, and our renderer."""

from __future__ import annotations

import numpy as np

from arcbench.envs.pusht import GOAL_POSE, PushTEnv

# A mid-rollout restore rebuilds the space, so pymunk's contact warm-start cache is lost and the
# reference's settling substep is taken again; measured over 32 random candidates: <= 2 px.
MID_RESTORE_TOL_PX = 5.0


def test_rebuild_is_exact_and_mid_restore_close() -> None:
    env = PushTEnv()
    rng = np.random.default_rng(0)
    anchor = env.sample_anchor(rng, "test")
    starts = np.repeat(anchor.start[None], 16, axis=0)
    actions = rng.normal(0, 0.2, size=(16, 30, 2))
    first = env.rollout(starts, actions)
    np.testing.assert_array_equal(first, env.rollout(starts, actions))
    resumed = env.rollout(first[:, 10], actions[:, 10:])
    assert np.abs(resumed[:, -1, :4] - first[:, -1, :4]).max() < MID_RESTORE_TOL_PX


def test_goal_is_the_scripted_segment_end() -> None:
    env = PushTEnv()
    anchor = env.sample_anchor(np.random.default_rng(3), "test")
    replay = env.rollout(anchor.start[None], anchor.goal_actions[None])[0, -1]
    np.testing.assert_array_equal(replay, anchor.goal)
    assert anchor.goal_actions.shape == (30, 2)


def test_success_thresholds_and_cost() -> None:
    env = PushTEnv()
    goal = np.array([[100.0, 100.0, 200.0, 200.0, 1.0, 0.0, 0.0]])
    near = goal + np.array([[10.0, 0, 10.0, 0, np.pi / 10, 0, 0]])  # 14.1 px, 0.31 rad
    far = goal + np.array([[15.0, 0, 15.0, 0, 0, 0, 0]])  # 21.2 px
    turned = goal + np.array([[0, 0, 0, 0, np.pi / 8, 0, 0]])  # 0.39 rad > pi/9
    assert (
        env.success(near, goal)[0]
        and not env.success(far, goal)[0]
        and not env.success(turned, goal)[0]
    )
    wrapped = goal.copy()
    wrapped[0, 4] = 1.0 + 2 * np.pi - 0.1  # the angle difference wraps to -0.1
    np.testing.assert_allclose(env.true_cost(wrapped, goal), [0.1 / np.pi])
    np.testing.assert_allclose(env.true_cost(far, goal), [np.hypot(15, 15) / 512])


def test_render_draws_goal_block_and_agent() -> None:
    env = PushTEnv()
    state = np.array([[100.0, 100.0, 400.0, 100.0, 0.0, 0.0, 0.0]])
    img = env.render(state, 64)[0]
    assert img.shape == (64, 64, 3)
    scale = 64 / 512
    x, y, angle = GOAL_POSE
    stem = np.array(
        [x - np.sin(angle) * 75.0, y + np.cos(angle) * 75.0]
    )  # inside the goal T's stem
    gx, gy = (stem * scale).astype(int)
    assert tuple(img[gy, gx]) == (144, 238, 144)  # green goal T
    ax, ay = int(100 * scale), int(100 * scale)
    assert img[ay, ax, 2] > 200 and img[ay, ax, 0] < 120  # blue agent
    bx, by = int(400 * scale), int(115 * scale)
    assert tuple(img[by, bx]) == tuple(
        min(255, int(c * 1.2)) for c in (119, 136, 153)
    )  # block fill
