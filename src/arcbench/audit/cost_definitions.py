"""The official evaluation's true cost, as a sensitivity of the audit to the cost definition.

The paper defines the true cost as "the distance between the candidate's executed terminal state
and the goal terminal state". This project's reading (`Env.true_cost`, docs/envs/README.md) weighs
the task-relevant coordinates in comparable units; the official evaluation's `state_dist` is
another reading, the L2 over the raw state vector (`eval_state` of DINO-WM / JEPA-WM), and for
MetaWorld its `success_dist`, the tcp to the task's target:

- PointMaze: L2 over the 4-d state (x, y, vx, vy), world units and units per second;
- Wall: L2 over the dot's 2-d position, in pixels;
- Push-T: L2 over the 7-d state (agent xy, block xy, block angle mod 2 pi, agent velocity), in
  pixels, radians and pixels per second, the angle difference *not* wrapped, as the official
  code subtracts the stored angles;
- MetaWorld: tcp centre to the task target, in metres.

Each is computed from the executed terminals that `costs.parquet` already stores and the goals
of `anchors.parquet`, into its own artifact (`official_costs.parquet`), so `costs.parquet` stays
byte-identical. The grids have no official evaluation and so no official cost.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pyarrow as pa

from arcbench.formats import tables

CostFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _state_l2(dims: int) -> CostFn:
    return lambda terminal, goal: np.linalg.norm(terminal[:, :dims] - goal[:, :dims], axis=1)


def _tcp_to_target(terminal: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """MetaWorld's success distance: the terminal's tcp to its task target. The state vector of
    arcbench.envs.metaworld ends with target (3) then tcp (3); it is sliced here rather than
    through that module, so that the table's jobs do not rerun on every edit of the simulator
    (a test checks the slices against `MetaWorldEnv.tcp` and `.target`)."""
    return np.linalg.norm(terminal[:, -3:] - terminal[:, -6:-3], axis=1)


OFFICIAL_COSTS: dict[str, CostFn] = {
    "pointmaze": _state_l2(4),
    "wall": _state_l2(2),
    "pusht": _state_l2(7),
    "metaworld": _tcp_to_target,
}


def official_costs(env: str, anchors: pa.Table, costs: pa.Table, tau: float) -> bytes:
    """`official_costs.parquet` of a pool: per candidate its official cost and, per anchor,
    whether the official costs of its candidates spread by more than `tau` (the `useful` rule
    of `costs.parquet`, in the official cost's units)."""
    if env not in OFFICIAL_COSTS:
        raise ValueError(f"{env}: no official cost (defined for {sorted(OFFICIAL_COSTS)})")
    rows = tables.anchor_rows(anchors, costs)
    goal = tables.list_column(anchors, "goal")[rows]
    cost = OFFICIAL_COSTS[env](tables.list_column(costs, "terminal"), goal)
    return tables.to_bytes(
        "official_costs",
        {
            "anchor_id": costs.column("anchor_id").to_numpy(),
            "cand_id": costs.column("cand_id").to_numpy(),
            "official_cost": cost,
            "useful": tables.spread_exceeds(rows, anchors.num_rows, cost, tau),
        },
    )
