"""The environment protocol every simulator implements, batch-first and deterministic.

States are float64 arrays `[N, state_dim]` holding the *complete* simulator state (or, where the
simulator keeps hidden state such as MuJoCo warm starts, everything needed to restore it
exactly): replaying a candidate means restoring that state, never re-seeding and hoping.
Actions are in env units, `[N, T, action_dim]` env steps; a model action is `frameskip`
consecutive env actions.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

SPLITS = ("train", "val", "test")


@dataclass(frozen=True)
class Anchor:
    """One audit instance before candidates: start and goal states.

    `goal_actions` [T, A] is set where the goal is reached by a known action sequence (Push-T
    and MetaWorld goals are states along a scripted segment), else None.
    """

    start: np.ndarray
    goal: np.ndarray
    goal_actions: np.ndarray | None = None


class Env(ABC):
    """A simulator behind the batch-first protocol."""

    name: str
    state_dim: int
    action_dim: int
    proprio_dim: int
    frameskip: int = 5
    # (low, high) of every action dim, where the env's action space is a box; a planner clips
    # its denormalised actions to it before they are executed
    action_box: tuple[float, float] | None = None

    @abstractmethod
    def sample_anchor(self, rng: np.random.Generator, split: str) -> Anchor:
        """A start and goal as in the official evaluation (split-specific only through `rng`)."""

    def episode_anchor(self, rng: np.random.Generator, steps: int) -> Anchor:
        """A closed-loop episode's start and goal for an episode of `steps` env steps, as the
        official planning evaluation draws them; where the goal does not depend on the
        episode's length (random goal states), the fixed-candidate anchor."""
        return self.sample_anchor(rng, "test")

    @abstractmethod
    def rollout(self, start_states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """Execute `actions` [N, T, A] from `start_states` [N, S]; return states [N, T + 1, S]."""

    @abstractmethod
    def render(self, states: np.ndarray, size: int) -> np.ndarray:
        """Observations of `states` [N, S] as uint8 RGB [N, size, size, 3]."""

    @abstractmethod
    def proprio(self, states: np.ndarray) -> np.ndarray:
        """Proprioceptive part of `states` [N, S] -> [N, P], as the world models receive it."""

    @abstractmethod
    def true_cost(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """Distance from executed terminal states to goal states, [N] (lower is better)."""

    @abstractmethod
    def success(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """The official success criterion, bool [N]."""

    def close(self) -> None:
        """Release renderer resources (an OpenGL context left to the garbage collector at
        interpreter exit fails noisily); simulators without one have nothing to release."""
        return None


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Map angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - angle, 2 * np.pi)


def resize_bilinear(images: np.ndarray, size: int) -> np.ndarray:
    """Bilinear resize of uint8 images [N, H, W, C] to [N, size, size, C] (half-pixel centres,
    as torchvision/cv2 do without antialiasing)."""
    _, h, w, _ = images.shape
    if (h, w) == (size, size):
        return images.copy()

    def axis(src: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        pos = np.clip((np.arange(size) + 0.5) * src / size - 0.5, 0, src - 1)
        lo = np.floor(pos).astype(int)
        hi = np.minimum(lo + 1, src - 1)
        return lo, hi, pos - lo

    y0, y1, fy = axis(h)
    x0, x1, fx = axis(w)
    img = images.astype(np.float64)
    top = (
        img[:, y0][:, :, x0] * (1 - fx)[None, None, :, None]
        + img[:, y0][:, :, x1] * fx[None, None, :, None]
    )
    bot = (
        img[:, y1][:, :, x0] * (1 - fx)[None, None, :, None]
        + img[:, y1][:, :, x1] * fx[None, None, :, None]
    )
    out = top * (1 - fy)[None, :, None, None] + bot * fy[None, :, None, None]
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)
