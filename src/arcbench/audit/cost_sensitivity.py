"""Table 2's columns under this project's true cost and under the official evaluation's.

Both definitions rank the same executed terminals (`costs.parquet` and `official_costs.parquet`
of one pool, `arcbench.audit.cost_definitions`), so the comparison is paired anchor by anchor:
how often the best candidate changes, and each metric's mean under both with bootstrap CIs over
the same resamples.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa

from arcbench.audit import metrics, stats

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
