"""Generic candidate families and the helpers env-specific ones are built from.

A family builder takes `(env, anchor, rng, n, horizon)` and returns `n` action sequences
`[n, horizon, action_dim]` in env units. Env-specific families (experts, heuristics) live beside
their simulator in `arcbench.envs.<env>.FAMILIES` and reuse these.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from arcbench.envs.base import Anchor, Env

Builder = Callable[[Env, Anchor, np.random.Generator, int, int], np.ndarray]
Policy = Callable[[np.ndarray, int], np.ndarray]


def uniform(low: float, high: float) -> Builder:
    """I.i.d. uniform actions per env step."""

    def build(
        env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
    ) -> np.ndarray:
        return rng.uniform(low, high, size=(n, horizon, env.action_dim))

    return build


def normal(std: float) -> Builder:
    """I.i.d. zero-mean Gaussian actions per env step."""

    def build(
        env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
    ) -> np.ndarray:
        return rng.normal(0.0, std, size=(n, horizon, env.action_dim))

    return build


def constant(draw: Builder) -> Builder:
    """One random action (from `draw`) held for the whole horizon."""

    def build(
        env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
    ) -> np.ndarray:
        return np.repeat(draw(env, anchor, rng, n, 1), horizon, axis=1)

    return build


def zero_action(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    return np.zeros((n, horizon, env.action_dim))


def straight_to_goal(magnitudes: tuple[float, ...]) -> Builder:
    """Constant pushes straight at the goal's position, ignoring walls, at several strengths."""

    def build(
        env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
    ) -> np.ndarray:
        delta = anchor.goal[:2] - anchor.start[:2]
        direction = delta / max(np.linalg.norm(delta), 1e-12)
        mags = np.resize(np.asarray(magnitudes), n)
        return np.repeat((mags[:, None] * direction[None])[:, None, :], horizon, axis=1)

    return build


def closed_loop(env: Env, start: np.ndarray, horizon: int, policy: Policy) -> np.ndarray:
    """Run a state-feedback policy for `horizon` env steps from `start` [n, S]; return its actions.

    Executing one env step at a time gives the same states as replaying the returned actions
    (each env's rollout restores the full state), so the actions are a faithful open-loop copy.
    """
    states = start.copy()
    actions = np.empty((len(start), horizon, env.action_dim))
    for t in range(horizon):
        actions[:, t] = policy(states, t)
        states = env.rollout(states, actions[:, t : t + 1])[:, -1]
    return actions


def waypoint_policy(
    waypoints: np.ndarray,
    gains: np.ndarray,
    reach: float,
    act: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray],
) -> Policy:
    """Follow `waypoints` [W, 2] in order, advancing once within `reach` of the current one;
    `act(states, targets, gains)` turns the current targets into actions."""
    index = np.zeros(len(gains), dtype=int)

    def policy(states: np.ndarray, t: int) -> np.ndarray:
        while True:
            target = waypoints[np.minimum(index, len(waypoints) - 1)]
            near = (np.linalg.norm(states[:, :2] - target, axis=1) < reach) & (
                index < len(waypoints) - 1
            )
            if not near.any():
                return act(states, target, gains)
            index[near] += 1

    return policy
