"""PointMaze: the D4RL maze2d U-Maze rebuilt on `mujoco` (no mujoco-py).

The MJCF is generated from the layout string with the D4RL physics: timestep 0.01, Euler, no
gravity, joint damping 1, friction .5, contact margin 0.002, a sphere of radius 0.1 on two slide
joints at world (1.2, 1.2), motors with gear 100 and ctrlrange [-1, 1], one wall box of half-size
0.5 per '#' cell centred at (row + 1, col + 1). An env step clips the action to [-1, 1] and the
velocity to +-5 (once, before simulating), then runs 5 substeps, as D4RL's `MazeEnv.step`.

State = qpos + qvel = [x, y, vx, vy] in qpos coordinates (world = qpos + 1.2). Batched rollouts
go through `mujoco.rollout` one env step (5 substeps) at a time, clipping velocities in between.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from arcbench.envs import families
from arcbench.envs.base import Anchor, Env
from arcbench.envs.mazes import U_MAZE, bfs_distances, parse_layout

SUBSTEPS = 5
VEL_CLIP = 5.0
SUCCESS_DIST = 0.5
INIT_VEL = 5.23  # start and goal velocities ~ U[-5.23, 5.23], as the official sampler


def maze_xml(maze: str) -> str:
    """MJCF of D4RL's `point_maze(maze_str)` for a layout string."""
    walls = parse_layout(maze)
    boxes = "\n".join(
        f'    <geom name="wall_{r}_{c}" type="box" conaffinity="1" material="wall" pos="{r + 1.0} {c + 1.0} 0" size="0.5 0.5 0.2"/>'
        for r, c in np.argwhere(walls)
    )
    return f"""<mujoco model="point_maze">
  <compiler inertiafromgeom="true" angle="radian"/>
  <option timestep="0.01" gravity="0 0 0" iterations="20" integrator="Euler"/>
  <default>
    <joint damping="1" limited="false"/>
    <geom friction=".5 .1 .1" density="1000" margin="0.002" condim="1" contype="2" conaffinity="1"/>
  </default>
  <asset>
    <texture type="2d" name="groundplane" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3" width="100" height="100"/>
    <material name="groundplane" texture="groundplane" texrepeat="20 20"/>
    <material name="wall" rgba=".7 .5 .3 1"/>
    <material name="target" rgba=".6 .3 .3 1"/>
  </asset>
  <visual>
    <headlight ambient=".4 .4 .4" diffuse=".8 .8 .8" specular="0.1 0.1 0.1"/>
    <map znear=".01"/>
    <quality shadowsize="0" offsamples="0"/>
  </visual>
  <worldbody>
    <geom name="ground" size="40 40 0.25" pos="0 0 -0.1" type="plane" contype="1" conaffinity="0" material="groundplane"/>
    <body name="particle" pos="1.2 1.2 0">
      <geom name="particle_geom" type="sphere" size="0.1" rgba="0.0 0.0 1.0 0.0" contype="1"/>
      <site name="particle_site" pos="0 0 0" size="0.2" rgba="0.3 0.6 0.3 1"/>
      <joint name="ball_x" type="slide" pos="0 0 0" axis="1 0 0"/>
      <joint name="ball_y" type="slide" pos="0 0 0" axis="0 1 0"/>
    </body>
    <site name="target_site" pos="10 10 0" size="0.2" material="target"/>
{boxes}
  </worldbody>
  <actuator>
    <motor joint="ball_x" ctrlrange="-1.0 1.0" ctrllimited="true" gear="100"/>
    <motor joint="ball_y" ctrlrange="-1.0 1.0" ctrllimited="true" gear="100"/>
  </actuator>
</mujoco>
"""


def in_u_maze(xy: np.ndarray) -> np.ndarray:
    """The official U-shaped rejection region for start/goal positions (qpos coordinates)."""
    x, y = xy[..., 0], xy[..., 1]
    arms = ((x >= 0.5) & (x <= 1.1)) | ((x >= 2.5) & (x <= 3.1))
    bridge = (x > 1.1) & (x < 2.5) & (y >= 2.5) & (y <= 3.1)
    return (arms | bridge) & (y >= 0.5) & (y <= 3.1)


class PointMazeEnv(Env):
    """D4RL maze2d U-Maze on MuJoCo."""

    name = "pointmaze"
    state_dim = 4
    action_dim = 2
    proprio_dim = 4
    action_box = (-1.0, 1.0)

    def __init__(self, maze: str = U_MAZE) -> None:
        self.model = mujoco.MjModel.from_xml_string(maze_xml(maze))
        self.data = mujoco.MjData(self.model)
        self.nstate = mujoco.mj_stateSize(self.model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        self._renderer: mujoco.Renderer | None = None
        self._renderer_size = 0

    def sample_anchor(self, rng: np.random.Generator, split: str) -> Anchor:
        def sample_state() -> np.ndarray:
            while True:
                xy = rng.uniform(0.5, 3.1, size=2)
                if in_u_maze(xy):
                    return np.concatenate([xy, rng.uniform(-INIT_VEL, INIT_VEL, size=2)])

        return Anchor(start=sample_state(), goal=sample_state())

    def _full_state(self, states: np.ndarray) -> np.ndarray:
        """[N, 4] qpos+qvel -> MuJoCo full physics state vectors (time 0, no activations)."""
        full = np.zeros((len(states), self.nstate))
        full[:, 1:3] = states[:, :2]  # [time, qpos(2), qvel(2), ...]
        full[:, 3:5] = states[:, 2:4]
        return full

    def rollout(self, start_states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        n, horizon, _ = actions.shape
        out = np.empty((n, horizon + 1, 4))
        out[:, 0] = start_states
        full = self._full_state(start_states)
        control = np.repeat(np.clip(actions, -1.0, 1.0)[:, :, None, :], SUBSTEPS, axis=2)
        for t in range(horizon):
            full[:, 3:5] = np.clip(full[:, 3:5], -VEL_CLIP, VEL_CLIP)
            traj, _ = mj_rollout.rollout(self.model, self.data, full, control[:, t])
            full = traj[:, -1].copy()
            out[:, t + 1] = full[:, 1:5]
        return out

    def render(self, states: np.ndarray, size: int) -> np.ndarray:
        """Top-down (azimuth 90, elevation -90), shadows off, framed on the maze.

        The official route uses mujoco-py's default framing (model extent); MuJoCo 3 counts the
        40 m ground plane in the extent, which would shrink the maze to a third of the frame and
        the particle to a pixel at 64 px, so the camera is fitted to the wall boxes instead.
        """
        if self._renderer is None or self._renderer_size != size:
            if self._renderer is not None:
                self._renderer.close()
            self._renderer = mujoco.Renderer(self.model, height=size, width=size)
            self._renderer_size = size
        data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, data)
        camera = mujoco.MjvCamera()
        mujoco.mjv_defaultFreeCamera(self.model, camera)
        walls = data.geom_xpos[1:]  # every geom but the ground plane; walls bound the maze
        walls = walls[self.model.geom_type[1:] == mujoco.mjtGeom.mjGEOM_BOX]
        lo, hi = walls.min(axis=0) - 0.5, walls.max(axis=0) + 0.5
        camera.lookat[:] = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0]
        half_span = max(hi[0] - lo[0], hi[1] - lo[1]) / 2
        camera.distance = 1.02 * half_span / np.tan(np.deg2rad(self.model.vis.global_.fovy) / 2)
        camera.azimuth, camera.elevation = 90.0, -90.0
        images = np.empty((len(states), size, size, 3), dtype=np.uint8)
        for i, state in enumerate(states):
            data.qpos[:] = state[:2]
            data.qvel[:] = state[2:4]
            mujoco.mj_forward(self.model, data)
            self._renderer.update_scene(data, camera)
            images[i] = self._renderer.render()
        return images

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def proprio(self, states: np.ndarray) -> np.ndarray:
        return states[:, :4].copy()

    def true_cost(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """xy L2 distance in world units."""
        return np.linalg.norm(terminal[:, :2] - goal[:, :2], axis=1)

    def success(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        return np.linalg.norm(terminal[:, :2] - goal[:, :2], axis=1) < SUCCESS_DIST


# -- candidate families -------------------------------------------------------------------------
def pointmaze_expert(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """A velocity-tracking controller along the breadth-first cell path to the goal."""
    free = ~parse_layout(U_MAZE)
    cell = lambda xy: (int(np.rint(xy[0] + 0.2)), int(np.rint(xy[1] + 0.2)))  # noqa: E731  qpos -> cell
    dist = bfs_distances(free, cell(anchor.goal))
    path = [cell(anchor.start)]
    while dist[path[-1]] > 0:
        r, c = path[-1]
        path.append(
            min(
                ((r + dr, c + dc) for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1))),
                key=lambda p: dist[p],
            )
        )
    waypoints = np.array([[r - 0.2, c - 0.2] for r, c in path[1:-1]] + [list(anchor.goal[:2])])
    vmax = np.resize(np.array([4.0, 2.5]), n)

    def act(states: np.ndarray, target: np.ndarray, gains: np.ndarray) -> np.ndarray:
        desired = 4.0 * (target - states[:, :2])
        speed = np.linalg.norm(desired, axis=1, keepdims=True)
        desired *= np.minimum(1.0, gains[:, None] / np.maximum(speed, 1e-12))
        return np.clip(0.5 * (desired - states[:, 2:4]), -1.0, 1.0)

    start = np.repeat(anchor.start[None], n, axis=0)
    return families.closed_loop(
        env, start, horizon, families.waypoint_policy(waypoints, vmax, 0.3, act)
    )


FAMILIES = {
    "expert": pointmaze_expert,
    "straight_to_goal": families.straight_to_goal((1.0, 0.5, 0.25)),
    "random_iid": families.uniform(-1.0, 1.0),
    "random_constant": families.constant(families.uniform(-1.0, 1.0)),
    "zero_action": families.zero_action,
}


def make(settings: dict, pool_seed: int) -> PointMazeEnv:
    return PointMazeEnv()


# -- offline data collection --------------------------------------------------------------------
def collect(
    env: Env, rng: np.random.Generator, n: int, length: int
) -> tuple[np.ndarray, np.ndarray]:
    """Starts anywhere in the U (with the official velocity range); uniform random actions."""
    starts = np.stack([env.sample_anchor(rng, "train").start for _ in range(n)])
    return starts, rng.uniform(-1.0, 1.0, size=(n, length, env.action_dim))
