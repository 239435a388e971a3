"""DotWall (DINO-WM's "Wall", from the PLDM wall code), vectorised in numpy.

A dot in a 65x65 pixel world (x = column, y = row) with border lines at 4 and 60 and a vertical
wall band x in [29, 35] broken by a door y in [26, 34]. One env step moves the dot by 2 * action
(no clipping) unless the segment crosses a wall, in which case the dot is placed at the crossing,
pushed back by the reference's deterministic 0.5 px "noise" and kept inside the room.

Geometry follows the reference exactly, with one deliberate difference on a measure-zero set:
crossings are computed parametrically, so a move exactly parallel to a line never "crosses" it,
where the reference's slope form divides by zero and yields NaN coordinates.
"""

from __future__ import annotations

import numpy as np
from scipy import stats as sstats

from arcbench.envs import families
from arcbench.envs.base import Anchor, Env, resize_bilinear

IMG = 65
BORDER = 5  # border lines at BORDER - 1 and IMG - BORDER
WALL_X = 32
HALF_WIDTH = 3  # wall_width 6 // 2
DOOR_Y = 30
DOOR_SPACE = 4
DOT_STD = 1.7
LEFT_FACE, RIGHT_FACE = WALL_X - HALF_WIDTH, WALL_X + HALF_WIDTH
DOOR_BOT, DOOR_TOP = DOOR_Y - DOOR_SPACE, DOOR_Y + DOOR_SPACE
LOW_LINE, HIGH_LINE = BORDER - 1, IMG - BORDER
SUCCESS_PX = 4.5


def _cross_vertical(
    p1: np.ndarray, p2: np.ndarray, x_line: np.ndarray, door: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Does p1->p2 meet the line x = x_line (outside the door where `door`)? Returns (hit, y)."""
    touches = np.sign(p1[:, 0] - x_line) * np.sign(p2[:, 0] - x_line) <= 0.1
    dx = p2[:, 0] - p1[:, 0]
    safe = np.where(dx == 0, 1.0, dx)
    y = p1[:, 1] + (x_line - p1[:, 0]) / safe * (p2[:, 1] - p1[:, 1])
    hit = touches & (dx != 0)
    in_door = (y >= DOOR_BOT) & (y <= DOOR_TOP)
    return hit & ~(door & in_door), y


def _cross_horizontal(
    p1: np.ndarray, p2: np.ndarray, y_line: float
) -> tuple[np.ndarray, np.ndarray]:
    """Does p1->p2 meet the line y = y_line? Returns (hit, x)."""
    touches = np.sign(p1[:, 1] - y_line) * np.sign(p2[:, 1] - y_line) <= 0.1
    dy = p2[:, 1] - p1[:, 1]
    safe = np.where(dy == 0, 1.0, dy)
    x = p1[:, 0] + (y_line - p1[:, 1]) / safe * (p2[:, 0] - p1[:, 0])
    return touches & (dy != 0), x


def wall_step(pos: np.ndarray, action: np.ndarray) -> np.ndarray:
    """One env step for a batch: positions [N, 2], actions [N, 2] -> positions [N, 2]."""
    p1 = pos
    p2 = pos + 2.0 * action
    out = p2.copy()
    dy = p2[:, 1] - p1[:, 1]

    # 1. Leaving the door passage through its top or bottom edge while inside the wall band.
    done = np.zeros(len(pos), dtype=bool)
    for edge, moving, push_y in ((DOOR_TOP, dy > 0, -0.5), (DOOR_BOT, dy < 0, 0.5)):
        crosses = (
            moving & ((p2[:, 1] - edge) * np.sign(dy) > 0) & ((p1[:, 1] - edge) * np.sign(dy) < 0)
        )
        _, x = _cross_horizontal(p1, p2, edge)
        blocked = crosses & (x >= LEFT_FACE) & (x <= RIGHT_FACE) & ~done
        out[blocked] = np.stack([x[blocked] + 0.5, np.full(blocked.sum(), edge + push_y)], axis=1)
        done |= blocked

    # 2. The near wall face (with its door) and the far border, then the top/bottom borders.
    left_of_wall = p1[:, 0] < WALL_X
    left = np.where(left_of_wall, LOW_LINE, RIGHT_FACE).astype(float)
    right = np.where(left_of_wall, LEFT_FACE, HIGH_LINE).astype(float)
    v_hit, v_y = _cross_vertical(p1, p2, left, ~left_of_wall)
    r_hit, r_y = _cross_vertical(p1, p2, right, left_of_wall)
    v_x = np.where(v_hit, left, right)
    v_y = np.where(v_hit, v_y, r_y)
    v_hit = v_hit | r_hit
    t_hit, t_x = _cross_horizontal(p1, p2, LOW_LINE)
    b_hit, b_x = _cross_horizontal(p1, p2, HIGH_LINE)
    h_x = np.where(t_hit, t_x, b_x)
    h_y = np.where(t_hit, LOW_LINE, HIGH_LINE).astype(float)
    h_hit = t_hit | b_hit

    v_point = np.stack([v_x, v_y], axis=1)
    h_point = np.stack([h_x, h_y], axis=1)
    v_first = np.linalg.norm(p1 - v_point, axis=1) < np.linalg.norm(p1 - h_point, axis=1)
    use_v = v_hit & (~h_hit | v_first)
    use_h = h_hit & ~use_v
    # The reference adds ones(2) * 0.5 with the crossing axis signed away from the wall.
    v_noise = np.stack([0.5 * np.sign(p1[:, 0] - v_x), np.full(len(pos), 0.5)], axis=1)
    h_noise = np.stack([np.full(len(pos), 0.5), 0.5 * np.sign(p1[:, 1] - h_y)], axis=1)
    point = np.where(use_v[:, None], v_point + v_noise, h_point + h_noise)
    x = np.clip(point[:, 0], left, right)
    y = np.clip(point[:, 1], LOW_LINE, HIGH_LINE)
    x = np.where(x <= left, left + 0.3, np.where(x >= right, right - 0.3, x))
    y = np.where(y <= LOW_LINE, LOW_LINE + 0.3, np.where(y >= HIGH_LINE, HIGH_LINE - 0.3, y))
    hit = (use_v | use_h) & ~done
    out[hit] = np.stack([x, y], axis=1)[hit]
    return out


def wall_mask() -> np.ndarray:
    """bool [IMG, IMG] (row = y, column = x): the wall band minus the door, plus border lines."""
    ys, xs = np.mgrid[0:IMG, 0:IMG]
    band = (xs >= LEFT_FACE) & (xs <= RIGHT_FACE) & ~((ys >= DOOR_BOT) & (ys <= DOOR_TOP))
    border = (xs == LOW_LINE) | (xs == HIGH_LINE) | (ys == LOW_LINE) | (ys == HIGH_LINE)
    return band | border


class WallEnv(Env):
    """DotWall behind the protocol. State = proprio = dot (x, y) in pixels."""

    name = "wall"
    state_dim = 2
    action_dim = 2
    proprio_dim = 2

    def sample_anchor(self, rng: np.random.Generator, split: str) -> Anchor:
        """Start and goal in opposite rooms, as DotWall.generate_random_state."""
        padding = 2 * DOT_STD
        border_padding = LOW_LINE + padding
        start_x = rng.uniform(border_padding, LEFT_FACE - padding)
        goal_x = rng.uniform(RIGHT_FACE + padding, IMG - 1 - border_padding)
        start_y, goal_y = rng.uniform(border_padding, IMG - 1 - border_padding, size=2)
        if rng.random() < 0.5:
            start_x, goal_x = goal_x, start_x
        return Anchor(start=np.array([start_x, start_y]), goal=np.array([goal_x, goal_y]))

    def rollout(self, start_states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        states = np.empty((len(start_states), actions.shape[1] + 1, 2))
        states[:, 0] = start_states
        for t in range(actions.shape[1]):
            states[:, t + 1] = wall_step(states[:, t], actions[:, t])
        return states

    def render(self, states: np.ndarray, size: int) -> np.ndarray:
        """White background, black walls, a red Gaussian dot; rendered at 65 px, then resized."""
        ys, xs = np.mgrid[0:IMG, 0:IMG].astype(float)
        d2 = (xs[None] - states[:, 0, None, None]) ** 2 + (ys[None] - states[:, 1, None, None]) ** 2
        dot = np.exp(-d2 / (2 * DOT_STD**2))
        gb = np.rint(255.0 * (1.0 - dot)).astype(np.uint8)
        img = np.stack([np.full_like(gb, 255), gb, gb], axis=-1)
        img[:, wall_mask()] = 0
        return resize_bilinear(img, size)

    def proprio(self, states: np.ndarray) -> np.ndarray:
        return states[:, :2].copy()

    def true_cost(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """Pixel L2 distance divided by 64 (the world's extent)."""
        return np.linalg.norm(terminal[:, :2] - goal[:, :2], axis=1) / 64.0

    def success(self, terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
        return np.linalg.norm(terminal[:, :2] - goal[:, :2], axis=1) < SUCCESS_PX


# -- candidate families -------------------------------------------------------------------------
def wall_expert(
    env: Env, anchor: Anchor, rng: np.random.Generator, n: int, horizon: int
) -> np.ndarray:
    """Through the door: to the door mouth on the start side, across, then to the goal."""
    side = -1.0 if anchor.start[0] < WALL_X else 1.0
    waypoints = np.array(
        [
            [WALL_X + side * (HALF_WIDTH + 2.0), DOOR_Y],
            [WALL_X - side * (HALF_WIDTH + 2.0), DOOR_Y],
            list(anchor.goal[:2]),
        ]
    )
    max_norm = np.resize(np.array([1.0, 0.75]), n)

    def act(states: np.ndarray, target: np.ndarray, gains: np.ndarray) -> np.ndarray:
        step = (target - states[:, :2]) / 2.0  # the env moves by 2 * action
        norm = np.linalg.norm(step, axis=1, keepdims=True)
        return step * np.minimum(1.0, gains[:, None] / np.maximum(norm, 1e-12))

    start = np.repeat(anchor.start[None], n, axis=0)
    return families.closed_loop(
        env, start, horizon, families.waypoint_policy(waypoints, max_norm, 1.0, act)
    )


FAMILIES = {
    "expert": wall_expert,
    "straight_to_goal": families.straight_to_goal((1.0, 0.6, 0.3)),
    "random_iid": families.normal(0.45),
    "random_constant": families.constant(families.normal(0.45)),
    "zero_action": families.zero_action,
}


def make(settings: dict, pool_seed: int) -> WallEnv:
    return WallEnv()


# -- offline data collection --------------------------------------------------------------------
def collect(
    env: Env, rng: np.random.Generator, n: int, length: int
) -> tuple[np.ndarray, np.ndarray]:
    """Correlated random walks (heading += von-Mises(0, 1/0.2) per step, step length
    truncated-N(1, 0.4) on [0.2, 1.8] px); a quarter start at the door heading through it."""
    left = rng.random(n) < 0.5  # in a room, never inside the wall band
    xs = np.where(
        left,
        rng.uniform(7.4, LEFT_FACE - 2 * DOT_STD, n),
        rng.uniform(RIGHT_FACE + 2 * DOT_STD, 56.6, n),
    )
    starts = np.column_stack([xs, rng.uniform(7.4, 56.6, n)])
    heading = rng.uniform(0, 2 * np.pi, n)
    crossing = rng.random(n) < 0.25
    side = rng.choice([-1.0, 1.0], size=n)
    starts[crossing, 0] = 32.0 + side[crossing] * rng.uniform(5.0, 12.0, crossing.sum())
    starts[crossing, 1] = rng.uniform(27.0, 33.0, crossing.sum())
    heading[crossing] = np.where(side[crossing] > 0, np.pi, 0.0)
    turns = rng.vonmises(0.0, 1 / 0.2, size=(n, length))
    turns[crossing] *= 0.2  # keep door crossers on course
    angles = heading[:, None] + np.cumsum(turns, axis=1)
    steps = sstats.truncnorm.rvs(-2.0, 2.0, loc=1.0, scale=0.4, size=(n, length), random_state=rng)
    actions = (
        np.stack([np.cos(angles), np.sin(angles)], axis=-1) * (steps / 2.0)[..., None]
    )  # env moves 2 * a
    return starts, actions
