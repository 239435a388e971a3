"""Closed-loop masking statistics (Table 6, Figure 5): replanning every chunk (k = 1) against
committing to k = 6, paired by episode.

Every confirmation episode runs at both k with the same start, goal and noise, so the
comparison is paired: the difference of success rates has a percentile bootstrap CI resampling
the pooled episode pairs (as the paper's [19.4, 36.1] implies), and the exact McNemar test reads
the discordant pairs. The sweep (every k on the first seed) gives Figure 5's lines, the pooled
k = 1 / k = 6 confirmation its markers with Wilson intervals.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
from scipy.stats import norm

from arcbench.audit import stats


def pairs(frame: pd.DataFrame, fast: int = 1, slow: int = 6) -> pd.DataFrame:
    """One row per (seed, episode) run at both k: success and planner queries of each."""
    cols = ["seed", "episode", "success", "planner_queries"]
    a = frame[frame["k"] == fast][cols]
    b = frame[frame["k"] == slow][cols]
    return a.merge(b, on=["seed", "episode"], suffixes=("_fast", "_slow"), validate="one_to_one")


def masking_row(
    frame: pd.DataFrame, level: float, resamples: int, seed: int, fast: int = 1, slow: int = 6
) -> dict[str, Any]:
    """Table 6's row of one env x model's episodes (every seed pooled)."""
    both = pairs(frame, fast, slow)
    if both.empty:
        raise ValueError(f"no episode ran at both k={fast} and k={slow}")
    a, b = both["success_fast"].to_numpy(bool), both["success_slow"].to_numpy(bool)
    lo, hi = stats.paired_bootstrap_ci(a.astype(float) - b.astype(float), level, resamples, seed)
    only_fast, only_slow = int((a & ~b).sum()), int((~a & b).sum())
    n = len(both)
    return {
        "pairs": n,
        "seeds": int(both["seed"].nunique()),
        f"k{fast}_success": int(a.sum()),
        f"k{slow}_success": int(b.sum()),
        f"k{fast}_rate": float(a.mean()),
        f"k{slow}_rate": float(b.mean()),
        "delta_pp": 100 * float(a.mean() - b.mean()),
        "ci_low_pp": 100 * lo,
        "ci_high_pp": 100 * hi,
        f"discordant_k{fast}_only": only_fast,
        f"discordant_k{slow}_only": only_slow,
        "mcnemar_p": stats.mcnemar_exact(only_fast, only_slow),
        "query_ratio": float(
            both["planner_queries_fast"].sum() / both["planner_queries_slow"].sum()
        ),
    }


def replan_rows(frame: pd.DataFrame, level: float) -> list[dict[str, Any]]:
    """Figure 5's table: the first seed's sweep (success per k) and the pooled confirmation at
    the smallest and largest k, each with its Wilson interval."""
    first = int(frame["seed"].min())
    rows = []
    groups = [("sweep", frame[frame["seed"] == first])]
    ks = sorted(frame["k"].unique())
    confirm = frame[frame["k"].isin([ks[0], ks[-1]])]
    groups.append(("confirmation", confirm))
    for group, part in groups:
        for k, runs in part.groupby("k", sort=True):
            n, s = len(runs), int(runs["success"].sum())
            lo, hi = stats.wilson_interval(s, n, level)
            rows.append(
                {
                    "key": f"{group} k={int(k)}",  # the paper comparison's row key
                    "group": group,
                    "k": int(k),
                    "seeds": int(runs["seed"].nunique()),
                    "episodes": n,
                    "successes": s,
                    "rate": s / n,
                    "wilson_low": lo,
                    "wilson_high": hi,
                    "mean_final_cost": float(np.mean(runs["final_cost"])),
                }
            )
    return rows


def diagnosis_rows(frame: pd.DataFrame, level: float) -> list[dict[str, Any]]:
    """The planning diagnosis' rows: success (Wilson interval) and final true cost per
    objective x budget x k over the same episodes."""
    rows = []
    keys = ["objective", "budget", "k", "iterations", "samples", "elites"]
    for key, runs in frame.groupby(keys, sort=True):
        n, s = len(runs), int(runs["success"].sum())
        lo, hi = stats.wilson_interval(s, n, level)
        rows.append(
            {
                **dict(
                    zip(keys, (v.item() if hasattr(v, "item") else v for v in key), strict=True)
                ),
                "episodes": n,
                "successes": s,
                "rate": s / n,
                "wilson_low": lo,
                "wilson_high": hi,
                "median_final_cost": float(np.median(runs["final_cost"])),
                "min_final_cost": float(np.min(runs["final_cost"])),
            }
        )
    return rows


def rescue_ratio(
    hi_rescued: int, hi_n: int, lo_rescued: int, lo_n: int, level: float
) -> tuple[float, float, float]:
    """Rescue-rate ratio high/low Mirage and its CI on the log scale (Katz), with the
    Haldane-Anscombe correction (+1/2 to every cell) so a zero cell still gives a finite ratio
    and interval: the point estimate is then the corrected ratio."""
    a, b = hi_rescued + 0.5, hi_n - hi_rescued + 0.5
    c, d = lo_rescued + 0.5, lo_n - lo_rescued + 0.5
    ratio = (a / (a + b)) / (c / (c + d))
    se = np.sqrt(1 / a - 1 / (a + b) + 1 / c - 1 / (c + d))
    z = float(norm.ppf(0.5 + level / 2))
    return float(ratio), float(ratio * np.exp(-z * se)), float(ratio * np.exp(z * se))


def enrichment_rows(
    episodes: pd.DataFrame, probe: pd.DataFrame, level: float, fast: int = 1, slow: int = 6
) -> list[dict[str, Any]]:
    """Rescue (success at k=fast, failure at k=slow) among high- vs low-Mirage episodes, by the
    first-plan prior regret: a median split (high: above the median) and, as a sensitivity row,
    the top vs the bottom quartile."""
    both = pairs(episodes, fast, slow).merge(probe[["seed", "episode", "prior_regret"]])
    both["rescued"] = both["success_fast"] & ~both["success_slow"]
    regret = both["prior_regret"]
    splits = {
        "median": (regret > regret.median(), regret <= regret.median()),
        "quartile": (regret >= regret.quantile(0.75), regret <= regret.quantile(0.25)),
    }
    rows = []
    for name, (high, low) in splits.items():
        hi, lo = both[high], both[low]
        ratio, r_lo, r_hi = rescue_ratio(
            int(hi["rescued"].sum()), len(hi), int(lo["rescued"].sum()), len(lo), level
        )
        rescued = both["rescued"]
        rows.append(
            {
                "split": name,
                "episodes": len(both),
                "high_n": len(hi),
                "high_rescued": int(hi["rescued"].sum()),
                "high_rate": float(hi["rescued"].mean()) if len(hi) else float("nan"),
                "low_n": len(lo),
                "low_rescued": int(lo["rescued"].sum()),
                "low_rate": float(lo["rescued"].mean()) if len(lo) else float("nan"),
                "ratio": ratio,
                "ratio_ci_low": r_lo,
                "ratio_ci_high": r_hi,
                "regret_rescued": float(regret[rescued].mean()) if rescued.any() else float("nan"),
                "regret_not_rescued": float(regret[~rescued].mean())
                if (~rescued).any()
                else float("nan"),
            }
        )
    return rows
