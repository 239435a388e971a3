"""Push-T on pymunk, in the JEPA-WM / DINO-WM variant, with our own renderer (no pygame).

World: 512 x 512, y down; four static segment walls of radius 2; a kinematic circular agent
(r 15) driven by a PD controller (k_p 100, k_v 20) over 10 substeps of 0.01 s per env step toward
`agent + 100 * action` (relative actions); the T block of the reference geometry (scale 30:
crossbar x in [-60, 60], y in [0, 30]; stem x in [-15, 15], y in [30, 120]; mass 1; centre of
gravity at the mean of the two part centroids; both inertias from the crossbar's vertices, as in
the reference), no gravity and space damping 0, so pushing is quasi-static.

State (7-D): agent x, y, block x, y, block angle mod 2 pi, agent vx, vy. The block's velocity
is not stored: damping 0 removes it every substep. Replaying from a state rebuilds the space, sets
the agent, the block angle *then* its position (the angle turns about the centre of gravity), and
takes one 0.01 s settling substep, exactly as the reference's reset-to-state.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pymunk

from arcbench.envs import families
from arcbench.envs.base import Anchor, Env, wrap_angle

WORLD = 512.0
SUBSTEPS = 10
DT = 0.01
K_P, K_V = 100.0, 20.0
ACTION_SCALE = 100.0
AGENT_RADIUS = 15.0
GOAL_POSE = (256.0, 256.0, np.pi / 4)
SUCCESS_PX, SUCCESS_ANGLE = 20.0, np.pi / 9
SCALE = 30.0
CROSSBAR = ((-2 * SCALE, SCALE), (2 * SCALE, SCALE), (2 * SCALE, 0.0), (-2 * SCALE, 0.0))
STEM = ((-SCALE / 2, SCALE), (-SCALE / 2, 4 * SCALE), (SCALE / 2, 4 * SCALE), (SCALE / 2, SCALE))
WALLS = (((5, 506), (5, 5)), ((5, 5), (506, 5)), ((506, 5), (506, 506)), ((5, 506), (506, 506)))
COLORS = {
    "wall": (211, 211, 211),  # LightGray
    "block": (119, 136, 153),  # LightSlateGray
    "goal": (144, 238, 144),  # LightGreen
    "agent": (65, 105, 225),  # RoyalBlue
}
ACTION_STD = 0.2  # the reference dataset's normalisation std, per axis


class Sim:
    """One pymunk space holding the agent, the T block and the walls."""

    def __init__(self, state: np.ndarray) -> None:
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.damping = 0.0
        for a, b in WALLS:
            self.space.add(pymunk.Segment(self.space.static_body, a, b, 2.0))
        self.agent = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.space.add(self.agent, pymunk.Circle(self.agent, AGENT_RADIUS))
        inertia = pymunk.moment_for_poly(1.0, CROSSBAR)
        self.block = pymunk.Body(1.0, 2 * inertia)
        bar, stem = pymunk.Poly(self.block, CROSSBAR), pymunk.Poly(self.block, STEM)
        self.block.center_of_gravity = (bar.center_of_gravity + stem.center_of_gravity) / 2
        self.space.add(self.block, bar, stem)
        self.agent.velocity = (float(state[5]), float(state[6]))
        self.agent.position = (float(state[0]), float(state[1]))
        self.block.angle = float(state[4])  # the angle first: it turns about the centre of gravity
        self.block.position = (float(state[2]), float(state[3]))
        self.space.step(DT)  # the reference's settling substep

    def step(self, action: np.ndarray) -> None:
        """One env step: PD control toward agent + 100 * action over 10 substeps."""
        target = (
            pymunk.Vec2d(*self.agent.position)
            + pymunk.Vec2d(float(action[0]), float(action[1])) * ACTION_SCALE
        )
        for _ in range(SUBSTEPS):
            accel = K_P * (target - self.agent.position) - K_V * self.agent.velocity
            self.agent.velocity += accel * DT
            self.space.step(DT)

    def state(self) -> np.ndarray:
        a, b = self.agent.position, self.block.position
        v = self.agent.velocity
        return np.array([a.x, a.y, b.x, b.y, self.block.angle % (2 * np.pi), v.x, v.y])


def tee_polygons(x: float, y: float, angle: float) -> list[np.ndarray]:
    """World-frame vertices [4, 2] of the two T parts at a body pose (origin = top of crossbar)."""
    c, s = np.cos(angle), np.sin(angle)
    rot = np.array([[c, -s], [s, c]])
    return [np.asarray(part) @ rot.T + (x, y) for part in (CROSSBAR, STEM)]


class PushTEnv(Env):
    """Push-T behind the protocol (serial: one pymunk space per candidate)."""

    name = "pusht"
    state_dim = 7
    action_dim = 2
    proprio_dim = 4

    def random_start(self, rng: np.random.Generator) -> np.ndarray:
        """A settled random state in the reference's random-state ranges, at rest."""
        start = np.array(
            [
                *rng.integers(50, 450, size=2),
                *rng.integers(100, 400, size=2),
                rng.uniform(-np.pi, np.pi) % (2 * np.pi),
                0.0,
                0.0,
            ],
            dtype=float,
        )
        return Sim(start).state()  # settle once, so the anchor is a state the sim reproduces

    def sample_anchor(self, rng: np.random.Generator, split: str) -> Anchor:
        """A random start; the goal is the state after 30 env steps of the scripted pusher,
        whose actions are kept for `expert_replay`."""
        start = self.random_start(rng)
        actions = scripted_pusher(start, 30, rng, noise=0.05)
        goal = self.rollout(start[None], actions[None])[0, -1]
        return Anchor(start=start, goal=goal, goal_actions=actions)

    def rollout(self, start_states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """States [N, T + 1, 7]; index 0 is the state after the reset's settling substep."""
        out = np.empty((len(start_states), actions.shape[1] + 1, 7))
        for i, (state, seq) in enumerate(zip(start_states, actions, strict=True)):
            sim = Sim(state)
            out[i, 0] = sim.state()
            for t, action in enumerate(seq):
                sim.step(action)
                out[i, t + 1] = sim.state()
        return out

    def render(self, states: np.ndarray, size: int) -> np.ndarray:
        """White canvas, the green goal T at (256, 256, pi/4), walls, the block (lightened fill,
        2 px outline in its colour) and the agent (a lighter inner disc), rasterised with 2 x 2
        supersampling directly at `size`."""
        return np.stack([_draw(state, size) for state in states])

    def proprio(self, states: np.ndarray) -> np.ndarray:
        """Agent position and velocity, as the reference's `proprio`."""
        return states[:, [0, 1, 5, 6]].copy()

    def true_cost(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """L2 of ((agent xy, block xy) / 512, wrapped block-angle difference / pi)."""
        pos = (terminal[:, :4] - goal[:, :4]) / WORLD
        ang = wrap_angle(terminal[:, 4] - goal[:, 4]) / np.pi
        return np.sqrt((pos**2).sum(axis=1) + ang**2)

    def success(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        pos_ok = np.linalg.norm(terminal[:, :4] - goal[:, :4], axis=1) < SUCCESS_PX
        return pos_ok & (np.abs(wrap_angle(terminal[:, 4] - goal[:, 4])) < SUCCESS_ANGLE)


# -- the scripted pusher ------------------------------------------------------------------------
def _block_centroid(state: np.ndarray) -> np.ndarray:
    """World position of the block's centre of gravity (local (0, 45))."""
    c, s = np.cos(state[4]), np.sin(state[4])
    return state[2:4] + np.array([-s * 45.0, c * 45.0])


def scripted_pusher(
    start: np.ndarray, horizon: int, rng: np.random.Generator, noise: float
) -> np.ndarray:
    """A closed-loop pusher: go behind the block (opposite the goal pose), then push through its
    centre toward the goal; relative actions of at most 0.25 (25 px) plus Gaussian noise."""
    sim = Sim(start)
    actions = np.empty((horizon, 2))
    goal_xy = (
        np.array(GOAL_POSE[:2]) + np.array([-np.sin(GOAL_POSE[2]), np.cos(GOAL_POSE[2])]) * 45.0
    )
    for t in range(horizon):
        state = sim.state()
        centre = _block_centroid(state)
        direction = goal_xy - centre
        direction /= max(np.linalg.norm(direction), 1e-9)
        behind = centre - direction * (75.0 + AGENT_RADIUS)
        agent = state[:2]
        rel = agent - centre
        lateral = abs(rel[0] * direction[1] - rel[1] * direction[0])
        behind_block = np.dot(rel, direction) < -50.0 and lateral < 20.0
        target = centre + direction * 40.0 if behind_block else behind
        step = (target - agent) / ACTION_SCALE
        norm = np.linalg.norm(step)
        step *= min(1.0, 0.25 / max(norm, 1e-9))
        actions[t] = step + rng.normal(0.0, noise, size=2)
        sim.step(actions[t])
    return actions


# -- candidate families -------------------------------------------------------------------------
def expert_replay(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """The goal segment's own actions with noise 0, 0.05, 0.1, 0.2 (env units)."""
    assert anchor.goal_actions is not None
    levels = np.resize(np.array([0.0, 0.05, 0.1, 0.2]), n)
    base = anchor.goal_actions[:horizon]
    return base[None] + rng.normal(0.0, 1.0, size=(n, *base.shape)) * levels[:, None, None]


def noisy_heuristic(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """Open loop: head for the block's centre, then keep pushing it toward the goal pose's centre."""
    centre = _block_centroid(anchor.start)
    goal_centre = (
        np.array(GOAL_POSE[:2]) + np.array([-np.sin(GOAL_POSE[2]), np.cos(GOAL_POSE[2])]) * 45.0
    )
    approach = centre - anchor.start[:2]
    push = goal_centre - centre
    out = np.empty((n, horizon, 2))
    for i in range(n):
        split = int(rng.integers(horizon // 4, 3 * horizon // 4))
        speed = rng.uniform(0.1, 0.25)
        first = approach / max(np.linalg.norm(approach), 1e-9) * speed
        second = push / max(np.linalg.norm(push), 1e-9) * speed
        out[i, :split] = first
        out[i, split:] = second
    return out + rng.normal(0.0, 0.05, size=out.shape)


def workspace_cycle(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """Loops around the workspace: relative actions that trace a circle of random radius."""
    out = np.empty((n, horizon, 2))
    for i in range(n):
        phase = rng.uniform(0, 2 * np.pi)
        turns = rng.choice([-1.0, 1.0])
        speed = rng.uniform(0.1, 0.25)
        theta = phase + turns * 2 * np.pi * np.arange(horizon) / horizon
        out[i] = speed * np.stack([np.cos(theta), np.sin(theta)], axis=1)
    return out


FAMILIES = {
    "expert_replay": expert_replay,
    "noisy_heuristic": noisy_heuristic,
    "random_iid": families.normal(ACTION_STD),
    "random_constant": families.constant(families.normal(ACTION_STD)),
    "workspace_cycle": workspace_cycle,
    "zero_action": families.zero_action,
}


def make(settings: dict, pool_seed: int) -> PushTEnv:
    return PushTEnv()


# -- rendering ----------------------------------------------------------------------------------
def _inside_convex(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Which of `points` [..., 2] lie in the convex polygon `poly` [K, 2] (either winding)."""
    edges = np.roll(poly, -1, axis=0) - poly
    rel = points[..., None, :] - poly
    cross = edges[:, 0] * rel[..., 1] - edges[:, 1] * rel[..., 0]
    return np.all(cross >= 0, axis=-1) | np.all(cross <= 0, axis=-1)


def _segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(((points - a) @ ab) / (ab @ ab), 0.0, 1.0)
    return np.linalg.norm(points - (a + t[..., None] * ab), axis=-1)


@cache
def _background(size: int, supersample: int) -> np.ndarray:
    """The static layer (white canvas, goal T, walls), supersampled, float [n, n, 3]."""
    n = size * supersample
    pts = _pixel_centres(n, 0, n, 0, n)
    img = np.full((n, n, 3), 255.0)
    for poly in tee_polygons(*GOAL_POSE):
        img[_inside_convex(pts, poly)] = COLORS["goal"]
    half_px = WORLD / n / 2
    for a, b in WALLS:
        img[_segment_distance(pts, np.array(a, float), np.array(b, float)) <= 2.0 + half_px] = (
            COLORS["wall"]
        )
    img.setflags(write=False)
    return img


def _pixel_centres(n: int, r0: int, r1: int, c0: int, c1: int) -> np.ndarray:
    """World coordinates [rows, cols, 2] of the supersampled pixel centres in a window."""
    step = WORLD / n
    xs = (np.arange(c0, c1) + 0.5) * step
    ys = (np.arange(r0, r1) + 0.5) * step
    return np.stack(np.meshgrid(xs, ys, indexing="xy"), axis=-1)


def _window(points: np.ndarray, margin: float, n: int) -> tuple[int, int, int, int]:
    """Pixel rows/cols covering `points` [K, 2] (world units) plus `margin`, clipped to the image."""
    lo = np.floor((points.min(axis=0) - margin) * n / WORLD).astype(int)
    hi = np.ceil((points.max(axis=0) + margin) * n / WORLD).astype(int)
    c0, r0 = np.clip(lo, 0, n)
    c1, r1 = np.clip(hi, 0, n)
    return int(r0), int(r1), int(c0), int(c1)


def _draw(state: np.ndarray, size: int, supersample: int = 2) -> np.ndarray:
    """One frame: the cached static layer, then the block and the agent drawn in their windows."""
    n = size * supersample
    img = _background(size, supersample).copy()
    light_block = tuple(min(255, int(c * 1.2)) for c in COLORS["block"])
    for poly in tee_polygons(state[2], state[3], state[4]):
        r0, r1, c0, c1 = _window(poly, 2.0, n)
        pts = _pixel_centres(n, r0, r1, c0, c1)
        inside = _inside_convex(pts, poly)
        edge = np.zeros(inside.shape, dtype=bool)
        for k in range(4):
            edge |= _segment_distance(pts, poly[k], poly[(k + 1) % 4]) <= 1.0
        view = img[r0:r1, c0:c1]
        view[inside] = light_block
        view[inside & edge] = COLORS["block"]
    r0, r1, c0, c1 = _window(state[None, :2], AGENT_RADIUS + 1.0, n)
    d = np.linalg.norm(_pixel_centres(n, r0, r1, c0, c1) - state[:2], axis=-1)
    view = img[r0:r1, c0:c1]
    view[d <= AGENT_RADIUS] = COLORS["agent"]
    view[d <= AGENT_RADIUS - 4] = tuple(min(255, int(c * 1.2)) for c in COLORS["agent"])
    down = img.reshape(size, supersample, size, supersample, 3).mean(axis=(1, 3))
    return np.clip(np.rint(down), 0, 255).astype(np.uint8)


# -- offline data collection --------------------------------------------------------------------
def collect(
    env: Env, rng: np.random.Generator, n: int, length: int
) -> tuple[np.ndarray, np.ndarray]:
    """The scripted pusher with noise 0.1 from random starts."""
    assert isinstance(env, PushTEnv)
    starts = np.stack([env.random_start(rng) for _ in range(n)])
    return starts, np.stack([scripted_pusher(s, length, rng, noise=0.1) for s in starts])
