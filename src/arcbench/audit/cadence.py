"""The encoder-swap cadence audit (Table 7): per env x backbone, success at k=1 and k=6 with
seed-level intervals - the statistic is the mean of the per-seed success rates, its interval
the exact percentile bootstrap over seeds (`stats.seed_bootstrap_interval`) - and the k1/k6
ratio, or "degenerate" where it would mislead: k=6 success is 0 (no ratio), or k=1 success is
below the floor (a model failing at both cadences has no masking to show). Not the paired
McNemar design of Table 6: episodes are summarised per seed first.
"""

from __future__ import annotations

from typing import Any

import pandas as pd

from arcbench.audit import stats


def degenerate(k1_rate: float, k6_rate: float, floor: float) -> bool:
    """Whether the k1/k6 ratio is not reported: k=6 success 0, or k=1 success below `floor`."""
    return k6_rate == 0.0 or k1_rate < floor


def cadence_row(
    frame: pd.DataFrame, level: float, floor: float, fast: int = 1, slow: int = 6
) -> dict[str, Any]:
    """One env x backbone's row from its episodes table (every seed, both k)."""
    row: dict[str, Any] = {"seeds": int(frame["seed"].nunique())}
    for k in (fast, slow):
        runs = frame[frame["k"] == k]
        if runs.empty:
            raise ValueError(f"no cadence episode ran at k={k}")
        per_seed = runs.groupby("seed", sort=True)["success"].mean().to_numpy(float)
        mean, low, high = stats.seed_bootstrap_interval(per_seed, level)
        row |= {
            f"k{k}_success": int(runs["success"].sum()),
            f"k{k}_episodes": len(runs),
            f"k{k}_rate": mean,
            f"k{k}_ci_low": low,
            f"k{k}_ci_high": high,
        }
    fast_rate, slow_rate = row[f"k{fast}_rate"], row[f"k{slow}_rate"]
    row["degenerate"] = degenerate(fast_rate, slow_rate, floor)
    row["ratio"] = float("nan") if row["degenerate"] else fast_rate / slow_rate
    return row
