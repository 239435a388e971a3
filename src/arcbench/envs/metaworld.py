"""MetaWorld reach-wall (`reach-wall-v3`) behind the protocol, with exact state restore.

MetaWorld's own `get_env_state`/`set_env_state` copy only qpos and qvel and miss the mocap target
that drives the hand (replays diverge). The state vector here is instead MuJoCo's
`mjSTATE_INTEGRATION` state (restored with `mj_setState`, no `mj_forward` after) plus the Python
attributes the next step reads: `curr_path_length`, `_prev_obs` (the observation stacks the
previous frame), `_last_stable_obs`, and the task's `_target_pos`; then, derived but recorded so
costs and success need no simulator, the tcp centre after the step's own `mj_forward`:

    [integration (n_int) | curr_path_length | _prev_obs (18) | _last_stable_obs (39) | target (3) | tcp (3)]

(The observation's first three values are the hand body, 4.5 cm above the tcp centre that
MetaWorld's reward and success flag use.)
"""

from __future__ import annotations

import os
import warnings

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np

from arcbench.envs import families
from arcbench.envs.base import Anchor, Env

TASK = "reach-wall-v3"
SUCCESS_DIST = 0.05
CAMERA = "corner2"
CAMERA_POS = (0.75, 0.075, 0.7)  # the reference overrides corner2's position
PREV_OBS, OBS, TARGET, TCP = 18, 39, 3, 3
MAX_PREFIX = 20  # random steps before an anchor, so starts are not all the reset pose


class MetaWorldEnv(Env):
    """reach-wall-v3 of `metaworld`; one env instance restores any anchor's state."""

    name = "metaworld"
    action_dim = 4
    proprio_dim = 4
    action_box = (-1.0, 1.0)

    def __init__(self, render_size: int = 64) -> None:
        import metaworld

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self._benchmark = metaworld.MT1(TASK, seed=0)
            self.env = self._benchmark.train_classes[TASK]()
            self.env.set_task(self._benchmark.train_tasks[0])
            self.env.reset()
        self.model, self.data = self.env.model, self.env.data
        self.spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self.n_int = mujoco.mj_stateSize(self.model, self.spec)
        self.state_dim = self.n_int + 1 + PREV_OBS + OBS + TARGET + TCP
        self._goal_site = self.model.site("goal").id
        self._renderer: mujoco.Renderer | None = None
        self._render_size = render_size

    # -- state vector ---------------------------------------------------------------------------
    def get_state(self) -> np.ndarray:
        """The state vector; valid after a reset or a step (both end with `mj_forward`)."""
        integ = np.empty(self.n_int)
        mujoco.mj_getState(self.model, self.data, integ, self.spec)
        env = self.env
        stable = env._last_stable_obs if env._last_stable_obs is not None else np.zeros(OBS)
        return np.concatenate(
            [integ, [env.curr_path_length], env._prev_obs, stable, env._target_pos, env.tcp_center]
        )

    def set_state(self, state: np.ndarray) -> None:
        n = self.n_int
        mujoco.mj_setState(self.model, self.data, state[:n], self.spec)
        env = self.env
        env.curr_path_length = int(state[n])
        env._prev_obs = state[n + 1 : n + 1 + PREV_OBS].copy()
        env._last_stable_obs = state[n + 1 + PREV_OBS : n + 1 + PREV_OBS + OBS].copy()
        env._target_pos = self.target(state[None])[0].copy()
        self.model.site_pos[self._goal_site] = env._target_pos

    def _obs(self, state: np.ndarray) -> np.ndarray:
        n = self.n_int + 1 + PREV_OBS
        return state[n : n + OBS]

    def tcp(self, states: np.ndarray) -> np.ndarray:
        """Tcp centre [N, 3] after each state's step."""
        return states[:, -TCP:]

    def target(self, states: np.ndarray) -> np.ndarray:
        """The task's target position [N, 3]."""
        return states[:, -TCP - TARGET : -TCP]

    # -- protocol -------------------------------------------------------------------------------
    def random_start(self, rng: np.random.Generator) -> np.ndarray:
        """A task (target behind the wall) and the state after 1-20 random steps from its reset."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            tasks = self._benchmark.train_tasks
            self.env.set_task(tasks[int(rng.integers(len(tasks)))])
            self.env.reset()
            for _ in range(int(rng.integers(1, MAX_PREFIX + 1))):
                self.env.step(np.append(rng.uniform(-1, 1, size=3), 0.0))
        return self.get_state()

    def sample_anchor(self, rng: np.random.Generator, split: str) -> Anchor:
        """A random start; the goal is the scripted expert's state 30 env steps later (its
        actions are kept for the `expert` family)."""
        start = self.random_start(rng)
        actions = self.expert(start, 30, rng, noise=0.0)
        goal = self.rollout(start[None], actions[None])[0, -1]
        return Anchor(start=start, goal=goal, goal_actions=actions)

    def episode_anchor(self, rng: np.random.Generator, steps: int) -> Anchor:
        """The official `mw-reach-wall` route: the goal is the scripted expert's state after
        the episode's `steps` env steps (no action noise) from the same start; its actions are
        kept for the `expert` family of the first-plan probe."""
        start = self.random_start(rng)
        actions = self.expert(start, steps, rng, noise=0.0)
        goal = self.rollout(start[None], actions[None])[0, -1]
        return Anchor(start=start, goal=goal, goal_actions=actions)

    def expert(
        self, start: np.ndarray, horizon: int, rng: np.random.Generator, noise: float
    ) -> np.ndarray:
        """MetaWorld's scripted `SawyerReachWallV3Policy`, closed loop, with action noise."""
        from metaworld.policies import SawyerReachWallV3Policy

        policy = SawyerReachWallV3Policy()
        self.set_state(start)
        obs = self._obs(start)
        actions = np.empty((horizon, 4))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for t in range(horizon):
                action = np.clip(policy.get_action(obs), -1, 1)
                actions[t] = (
                    np.clip(action + rng.normal(0.0, noise, size=4), -1, 1) if noise else action
                )
                obs, *_ = self.env.step(actions[t])
        return actions

    def rollout(self, start_states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        out = np.empty((len(start_states), actions.shape[1] + 1, self.state_dim))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for i, (state, seq) in enumerate(zip(start_states, actions, strict=True)):
                self.set_state(state)
                out[i, 0] = state
                for t, action in enumerate(seq):
                    self.env.step(action)
                    out[i, t + 1] = self.get_state()
        return out

    def render(self, states: np.ndarray, size: int) -> np.ndarray:
        """Camera corner2 at the reference's position, shadows and multisampling off."""
        if self._renderer is None or self._renderer.height != size:
            if self._renderer is not None:
                self._renderer.close()
            self.model.vis.quality.shadowsize = 0
            self.model.vis.quality.offsamples = 0
            self.model.light_castshadow[:] = 0
            self.model.cam_pos[self.model.camera(CAMERA).id] = CAMERA_POS
            self._renderer = mujoco.Renderer(self.model, height=size, width=size)
        scratch = mujoco.MjData(self.model)
        images = np.empty((len(states), size, size, 3), dtype=np.uint8)
        for i, state in enumerate(states):
            mujoco.mj_setState(self.model, scratch, state[: self.n_int], self.spec)
            self.model.site_pos[self._goal_site] = self.target(state[None])[0]
            mujoco.mj_forward(self.model, scratch)
            self._renderer.update_scene(scratch, camera=CAMERA)
            images[i] = self._renderer.render()[
                ::-1
            ]  # corner2 renders upside down, as the reference flips it
        return images

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def proprio(self, states: np.ndarray) -> np.ndarray:
        """obs[:4]: hand position and gripper opening, as the reference's proprio."""
        n = self.n_int + 1 + PREV_OBS
        return states[:, n : n + 4].copy()

    def true_cost(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """Tcp-to-goal-tcp distance in metres."""
        return np.linalg.norm(self.tcp(terminal) - self.tcp(goal), axis=1)

    def success(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """MetaWorld's own flag: tcp within 0.05 m of the task target."""
        return np.linalg.norm(self.tcp(terminal) - self.target(terminal), axis=1) <= SUCCESS_DIST


# -- candidate families -------------------------------------------------------------------------
def _as_mw(env: Env) -> MetaWorldEnv:
    assert isinstance(env, MetaWorldEnv)
    return env


def expert(env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int) -> np.ndarray:
    """The goal segment itself, then the closed-loop expert with action noise 0.1, 0.2, 0.3."""
    assert anchor.goal_actions is not None
    levels = [0.1, 0.2, 0.3]
    out = [anchor.goal_actions[:horizon]]
    out += [
        _as_mw(env).expert(anchor.start, horizon, rng, noise=levels[(i - 1) % 3])
        for i in range(1, n)
    ]
    return np.stack(out[:n])


def noisy_heuristic(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """Straight at the task target, ignoring the wall: a constant P-step with noise."""
    mw = _as_mw(env)
    delta = mw.target(anchor.start[None])[0] - mw.tcp(anchor.start[None])[0]
    gains = rng.uniform(5.0, 15.0, size=n)
    xyz = np.clip(gains[:, None] * delta[None], -1, 1)[:, None, :] + rng.normal(
        0.0, 0.1, size=(n, horizon, 3)
    )
    return np.concatenate([np.clip(xyz, -1, 1), np.zeros((n, horizon, 1))], axis=2)


def sinusoidal_xyz(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """Independent sinusoids on x, y, z (random amplitude, period, phase); gripper still."""
    t = np.arange(horizon)[None, :, None]
    amp = rng.uniform(0.3, 1.0, size=(n, 1, 3))
    period = rng.uniform(8.0, 30.0, size=(n, 1, 3))
    phase = rng.uniform(0, 2 * np.pi, size=(n, 1, 3))
    xyz = amp * np.sin(2 * np.pi * t / period + phase)
    return np.concatenate([xyz, np.zeros((n, horizon, 1))], axis=2)


FAMILIES = {
    "expert": expert,
    "noisy_heuristic": noisy_heuristic,
    "random_iid": families.uniform(-1.0, 1.0),
    "sinusoidal_xyz": sinusoidal_xyz,
    "random_constant": families.constant(families.uniform(-1.0, 1.0)),
    "zero_action": families.zero_action,
}


def make(settings: dict, pool_seed: int) -> MetaWorldEnv:
    return MetaWorldEnv()


# -- offline data collection --------------------------------------------------------------------
def collect(
    env: Env, rng: np.random.Generator, n: int, length: int
) -> tuple[np.ndarray, np.ndarray]:
    """The scripted expert with action noise 0.3 from random task starts."""
    mw = _as_mw(env)
    starts = np.stack([mw.random_start(rng) for _ in range(n)])
    return starts, np.stack([mw.expert(s, length, rng, noise=0.3) for s in starts])
