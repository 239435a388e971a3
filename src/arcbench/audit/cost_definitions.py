"""The official evaluation's true cost, as a sensitivity of the audit to the cost definition.

The paper defines the true cost as "the distance between the candidate's executed terminal state
and the goal terminal state". This project's reading (`Env.true_cost`, docs/method.md) weighs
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
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa

from arcbench.audit import metrics, stats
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
    high, low = np.full(anchors.num_rows, -np.inf), np.full(anchors.num_rows, np.inf)
    np.maximum.at(high, rows, cost)
    np.minimum.at(low, rows, cost)
    return tables.to_bytes(
        "official_costs",
        {
            "anchor_id": costs.column("anchor_id").to_numpy(),
            "cand_id": costs.column("cand_id").to_numpy(),
            "official_cost": cost,
            "useful": (high - low)[rows] > tau,
        },
    )


# Table 2's columns under each definition: per-anchor column of `metrics.per_anchor`, and
# whether a difference between the definitions is meaningful (regret is in each cost's units)
SENSITIVITY_METRICS = {
    "regret": ("top1_regret", False),
    "wrong_rate": ("wrong", True),
    "hit@1": ("hit@1", True),
}


def _best_sets(frame: pd.DataFrame, cost: str) -> pd.Series:
    """anchor_id -> frozenset of the candidates attaining the minimum of `cost`."""
    return frame.groupby("anchor_id").apply(
        lambda g: frozenset(g.loc[g[cost] == g[cost].min(), "cand_id"]), include_groups=False
    )


def sensitivity(
    scores: pa.Table, costs: pa.Table, official: pa.Table, settings: dict[str, Any]
) -> list[dict[str, Any]]:
    """Rows of one score table: on the project's useful anchors, how often the best candidate
    changes under the official cost, and each Table 2 metric under both definitions with
    percentile bootstrap CIs (the same anchor resamples for both, so the difference's CI is
    paired)."""
    ours = metrics.joined(scores, costs)
    theirs = metrics.joined(
        scores,
        official.rename_columns(["anchor_id", "cand_id", "true_cost", "useful"]),
        "score table (official costs)",
    )
    per_ours, per_theirs = metrics.per_anchor(ours), metrics.per_anchor(theirs)
    keep = per_ours["useful"].to_numpy()
    if not keep.any():
        raise ValueError(
            "no useful anchors: every anchor's candidates have (nearly) equal true costs"
        )
    best_ours, best_theirs = _best_sets(ours, "true_cost"), _best_sets(theirs, "true_cost")
    useful_ids = per_ours.loc[keep, "anchor_id"]
    changed = np.mean([not (best_ours[a] & best_theirs[a]) for a in useful_ids])
    counts = {
        "anchors": len(per_ours),
        "useful": int(keep.sum()),
        "useful_official": int(per_theirs["useful"].sum()),
        "useful_both": int((keep & per_theirs["useful"].to_numpy()).sum()),
        "best_changed": float(changed),
    }
    ci = lambda v: stats.paired_bootstrap_ci(  # noqa: E731
        v, settings["level"], settings["resamples"], settings["seed"]
    )
    rows = []
    for name, (column, comparable) in SENSITIVITY_METRICS.items():
        a = per_ours.loc[keep, column].to_numpy()
        b = per_theirs.loc[keep, column].to_numpy()
        (a_lo, a_hi), (b_lo, b_hi) = ci(a), ci(b)
        diff = (float((b - a).mean()), *ci(b - a)) if comparable else (np.nan,) * 3
        rows.append(
            {
                "metric": name,
                **counts,
                "ours": float(a.mean()),
                "ours_ci_low": a_lo,
                "ours_ci_high": a_hi,
                "official": float(b.mean()),
                "official_ci_low": b_lo,
                "official_ci_high": b_hi,
                "diff": diff[0],
                "diff_ci_low": diff[1],
                "diff_ci_high": diff[2],
            }
        )
    return rows
