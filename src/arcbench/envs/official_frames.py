"""Landmark checks that an env hands a released model the official frames and units.

A released JEPA-WM checkpoint was trained on the official datasets' proprio and images; it only
means something here if our simulators put the same physical landmarks at the same proprio
coordinates. Comparing distributions cannot show that (our collection policies differ from the
release's), so each check drives the env through its public protocol (`rollout`, `proprio`,
`render`) from start states written in the official frame and compares where known landmarks
end up with where the official geometry puts them:

- PointMaze: D4RL maze2d U-Maze walls in the qpos frame (box '#' at (r, c) spans
  [r - 0.7, r + 0.3] x [c - 0.7, c + 0.3] in qpos, particle radius 0.1). The official proprio
  mean (1.81, 1.94) is the centre of the U's free cells in that frame, and not in D4RL's world
  frame (qpos + 1.2).
- Wall: the wall band x in [29, 35], the door y in [26, 34] and the border lines 4 and 60, in the
  65-px image's (column, row) coordinates, for the dynamics and for the rendered frame.
- Push-T: the goal T at (256, 256, pi/4) and the agent position in pymunk pixels (y down) in the
  rendered frame; velocity in pixels per second.
- MetaWorld reach-wall: hand xyz in metres (reset pose (0, 0.6, 0.2), 1 cm of mocap per unit
  action and env step, the wall's near face at y = 0.74) and the gripper opening (1 = open).

Every frame of this project agrees with the release, so official mode needs no conversion at the
model boundary; a check that fails names the landmark and the expected and measured values.
The tolerances are physical (contact softness, PD lag), far below one landmark's spacing, so a
swapped axis or a shifted frame fails (tests/envs/test_official_frames.py shows each).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from arcbench.envs.base import Env
from arcbench.infra.errors import ArcbenchError


class FrameMismatch(ArcbenchError):
    """An env's proprio or image frame differs from the official one at a landmark."""


@dataclass(frozen=True)
class Landmark:
    """One landmark: where the official frame puts it, where the env put it, and how close
    (max abs difference per coordinate) counts as the same place."""

    env: str
    name: str
    expected: tuple[float, ...]
    measured: tuple[float, ...]
    tol: float

    @property
    def ok(self) -> bool:
        diff = np.abs(np.asarray(self.measured) - np.asarray(self.expected))
        return bool(np.all(diff <= self.tol))

    def describe(self) -> str:
        fmt = lambda v: "(" + ", ".join(f"{x:.4g}" for x in v) + ")"  # noqa: E731
        return (
            f"{self.env} {self.name}: expected {fmt(self.expected)} +- {self.tol:g}, "
            f"measured {fmt(self.measured)}"
        )


def _landmark(env: str, name: str, expected, measured, tol: float) -> Landmark:
    return Landmark(
        env,
        name,
        tuple(float(v) for v in np.atleast_1d(expected)),
        tuple(float(v) for v in np.atleast_1d(measured)),
        tol,
    )


def _push(env: Env, start: list[float], action: list[float], steps: int) -> np.ndarray:
    """Proprio [steps + 1, P] of holding one env action from `start`."""
    actions = np.tile(np.asarray(action, dtype=float), (1, steps, 1))
    states = env.rollout(np.asarray(start, dtype=float)[None], actions)[0]
    return env.proprio(states)


# -- PointMaze ----------------------------------------------------------------------------------
def pointmaze_landmarks(env: Env) -> list[Landmark]:
    """From the centre of U-Maze cell (1, 1), qpos (0.8, 0.8), push into each wall until it
    stops: the particle's centre rests 0.1 (its radius) inside the wall faces qpos x = 0.3
    (row 0), x = 1.3 (row 2), y = 0.3 (column 0) and, along the free cells (1, 2) and (1, 3),
    y = 3.3 (column 4); velocities come back as qvel (rest: 0)."""
    cell = [0.8, 0.8, 0.0, 0.0]
    out = []
    for name, action, expected in (
        ("rest against the row-0 wall (-x)", [-1, 0], (0.4, 0.8)),
        ("rest against the row-2 wall (+x)", [1, 0], (1.2, 0.8)),
        ("rest against the column-0 wall (-y)", [0, -1], (0.8, 0.4)),
        ("rest against the column-4 wall (+y)", [0, 1], (0.8, 3.2)),
    ):
        proprio = _push(env, cell, action, 30)
        out.append(_landmark("pointmaze", name, expected, proprio[-1, :2], 0.05))
    held = _push(env, [2.8, 2.8, 0.0, 0.0], [0, 0], 5)
    out.append(_landmark("pointmaze", "at rest in cell (3, 3)", (2.8, 2.8, 0, 0), held[-1], 1e-6))
    return out


# -- Wall ---------------------------------------------------------------------------------------
WALL_BAND, WALL_DOOR, WALL_BORDERS = (29, 35), (26, 34), (4, 60)


def wall_landmarks(env: Env) -> list[Landmark]:
    """Dynamics: the dot stops at the near wall face outside the door (pushed back 0.5 px),
    passes through the door, and stops at the border lines. Image (rendered at 65 px, no
    resize): the darkest dot pixel is at (row, column) = (y, x); wall pixels are black."""
    out = []
    for name, start, action, steps, expected, axis in (
        ("stopped by the wall's left face (+x)", [20, 15], [1, 0], 10, 29 - 0.5, 0),
        ("stopped by the wall's right face (-x)", [45, 45], [-1, 0], 10, 35 + 0.5, 0),
        ("through the door (+x)", [20, 30], [1, 0], 10, 40.0, 0),
        ("stopped by the bottom border (+y)", [15, 50], [0, 1], 10, 60 - 0.5, 1),
        ("stopped by the top border (-y)", [50, 12], [0, -1], 10, 4 + 0.5, 1),
    ):
        proprio = _push(env, start, action, steps)
        out.append(_landmark("wall", name, expected, proprio[-1, axis], 0.35))
    dot = np.array([[20.0, 41.0]])
    image = env.render(dot, 65)[0].astype(int)
    row, col = np.unravel_index(np.argmin(image[:, :, 1] + 255 * (image.sum(-1) == 0)), (65, 65))
    out.append(_landmark("wall", "dot pixel (x = column, y = row)", (20, 41), (col, row), 0))
    black = image.sum(-1) == 0
    probes = {  # (row, column) -> black?
        (15, 32): True,  # the band above the door
        (30, 32): False,  # the door
        (50, 29): True,  # the band's left edge
        (50, 28): False,
        (WALL_BORDERS[0], 15): True,
        (WALL_BORDERS[1], 15): True,
        (15, WALL_BORDERS[0]): True,
        (15, 10): False,
    }
    expected = tuple(float(v) for v in probes.values())
    measured = tuple(float(black[r, c]) for r, c in probes)
    out.append(_landmark("wall", "wall, door and border pixels", expected, measured, 0))
    return out


# -- Push-T -------------------------------------------------------------------------------------
PUSHT_GOAL = (256.0, 256.0, np.pi / 4)
# the T's area centroid in its body frame (crossbar 120 x 30 at y in [0, 30], stem 30 x 90 below)
PUSHT_AREA_CENTROID = (0.0, (3600 * 15 + 2700 * 75) / 6300)


def _pixels_centroid(mask: np.ndarray) -> tuple[float, float]:
    rows, cols = np.nonzero(mask)
    return float(cols.mean() + 0.5), float(rows.mean() + 0.5)  # pixel centres, (x, y)


def pusht_landmarks(env: Env) -> list[Landmark]:
    """Image at 512 px (the world's own pixels): the light-green goal T's centroid where the
    official goal pose (256, 256, pi/4) puts it, and the blue agent disc centred on proprio
    (x, y); one step toward +x moves proprio x up, with velocity in pixels per second."""
    state = np.array([[100.0, 420.0, 400.0, 100.0, 0.0, 0.0, 0.0]])
    image = env.render(state, 512)[0].astype(int)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    x, y, angle = PUSHT_GOAL
    c, s = np.cos(angle), np.sin(angle)
    cx, cy = PUSHT_AREA_CENTROID
    goal = (x + c * cx - s * cy, y + s * cx + c * cy)
    out = [
        _landmark(
            "pusht", "goal T centroid", goal, _pixels_centroid((g > r + 50) & (g > b + 50)), 2.0
        )
    ]
    proprio = env.proprio(state)[0]
    agent = _pixels_centroid((b > r + 60) & (b > g + 40))
    out.append(_landmark("pusht", "agent disc centre = proprio (x, y)", agent, proprio[:2], 1.0))
    moved = env.proprio(env.rollout(state, np.array([[[0.1, 0.0]]]))[0])
    dx = moved[1, 0] - moved[0, 0]
    out.append(_landmark("pusht", "one +x step: dy", 0.0, moved[1, 1] - moved[0, 1], 1e-6))
    # the agent covers dx px in the step's 0.1 s; a px/s velocity is of order dx / 0.1
    # (a px-per-step or normalised velocity would be 10x or 500x smaller); no x motion at all
    # (a swapped axis) leaves nothing to scale by, and the check fails
    ratio = moved[1, 2] / (dx / 0.1) if dx else np.inf
    out.append(_landmark("pusht", "velocity (px/s) / (dx / 0.1 s)", 1.0, ratio, 0.75))
    return out


# -- MetaWorld ----------------------------------------------------------------------------------
def metaworld_landmarks(env: Env) -> list[Landmark]:
    """From the state one zero-action step after reset: the hand at the reset pose, 10 steps of a
    unit action moving it ~6 cm along that axis only (the mocap moves 1 cm per step, the welded
    hand lags), the wall's near face at y = 0.74 stopping a low hand, and the gripper channel
    closing (1 = open)."""
    env.env.reset()  # type: ignore[attr-defined]
    start = env.rollout(env.get_state()[None], np.zeros((1, 1, 4)))[0, -1]  # type: ignore[attr-defined]
    out = [
        _landmark(
            "metaworld",
            "hand at the reset pose",
            (0.0, 0.6, 0.2),
            env.proprio(start[None])[0, :3],
            0.01,
        )
    ]
    for axis in range(3):
        action = np.zeros(4)
        action[axis] = 1.0
        proprio = env.proprio(env.rollout(start[None], np.tile(action, (1, 10, 1)))[0])
        expected = np.zeros(3)
        expected[axis] = 0.065
        out.append(
            _landmark(
                "metaworld",
                f"10 steps of +{'xyz'[axis]}",
                expected,
                proprio[-1, :3] - proprio[0, :3],
                0.025,
            )
        )
    proprio = env.proprio(env.rollout(start[None], np.tile([0.0, 1.0, -1.0, 0.0], (1, 40, 1)))[0])
    out.append(
        _landmark("metaworld", "low hand stopped before the wall (y)", 0.72, proprio[-1, 1], 0.02)
    )
    proprio = env.proprio(env.rollout(start[None], np.tile([0.0, 0.0, 0.0, 1.0], (1, 10, 1)))[0])
    out.append(
        _landmark("metaworld", "gripper open, then closed", (1.0, 0.57), proprio[[0, -1], 3], 0.1)
    )
    return out


LANDMARKS: dict[str, Callable[[Env], list[Landmark]]] = {
    "pointmaze": pointmaze_landmarks,
    "wall": wall_landmarks,
    "pusht": pusht_landmarks,
    "metaworld": metaworld_landmarks,
}


def check_official_frames(name: str, env: Env) -> list[Landmark]:
    """Every landmark of `name`; raises FrameMismatch listing each one that is off."""
    landmarks = LANDMARKS[name](env)
    bad = [lm.describe() for lm in landmarks if not lm.ok]
    if bad:
        raise FrameMismatch(
            f"{name}: {len(bad)} of {len(landmarks)} landmarks are not in the official frame:\n  "
            + "\n  ".join(bad)
        )
    return landmarks
