"""Our simulators put the official landmarks at the official proprio and pixel coordinates, and
each checker fails on the two frame bugs that would silently break a released checkpoint: a
swapped axis and a shifted origin."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
import pytest

from arcbench.envs.base import Env
from arcbench.envs.official_frames import FrameMismatch, check_official_frames
from arcbench.envs.registry import make_env

ENVS = ("pointmaze", "wall", "pusht", "metaworld")
# a realistic wrong origin per env: D4RL's world frame (qpos + 1.2); the 64-px resize of the
# 65-px world (half-pixel centres move by 0.5); the y-up frame centred on the table (pygame's y
# flipped); the hand body's height measured at the tcp (4.5 cm lower)
SHIFTS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "pointmaze": lambda p: p + np.array([1.2, 1.2, 0.0, 0.0]),
    "wall": lambda p: p * 64 / 65 + 0.5,
    "pusht": lambda p: p * np.array([1, -1, 1, -1]) + np.array([0, 512, 0, 0]),
    "metaworld": lambda p: p - np.array([0.0, 0.0, 0.045, 0.0]),
}


class Reframed:
    """An env whose proprio channel is remapped (the bug under test); all else delegates."""

    def __init__(self, inner: Env, remap: Callable[[np.ndarray], np.ndarray]) -> None:
        self.inner, self.remap = inner, remap

    def proprio(self, states: np.ndarray) -> np.ndarray:
        return self.remap(self.inner.proprio(states))

    def __getattr__(self, name: str):
        return getattr(self.inner, name)


def swap_xy(p: np.ndarray) -> np.ndarray:
    out = p.copy()
    out[:, [0, 1]] = p[:, [1, 0]]
    return out


@pytest.fixture(scope="module", params=ENVS)
def env(request: pytest.FixtureRequest) -> Iterator[tuple[str, Env]]:
    sim = make_env(request.param, {})
    yield request.param, sim
    sim.close()


def test_our_frames_are_the_official_ones(env: tuple[str, Env]) -> None:
    name, sim = env
    landmarks = check_official_frames(name, sim)
    assert len(landmarks) >= 4 and all(lm.ok for lm in landmarks)


def test_a_swapped_axis_fails(env: tuple[str, Env]) -> None:
    name, sim = env
    with pytest.raises(FrameMismatch, match=rf"{name}: .* not in the official frame"):
        check_official_frames(name, Reframed(sim, swap_xy))


def test_a_shifted_frame_fails(env: tuple[str, Env]) -> None:
    name, sim = env
    with pytest.raises(FrameMismatch, match=r"expected .* measured"):
        check_official_frames(name, Reframed(sim, SHIFTS[name]))
