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


def floor_row(frame: pd.DataFrame, fast: int = 1, slow: int = 6) -> dict[str, Any]:
    """Table 6's columns for a floor baseline's episodes (k = 0: it never replans, so its
    success is the same at every k): the floor's successes at both k, no difference, no
    discordant pair, no planner query (query ratio NaN)."""
    success = frame["success"].to_numpy(bool)
    n, s = len(success), int(success.sum())
    if not n:
        raise ValueError("a floor baseline with no episode")
    return {
        "pairs": n,
        "seeds": int(frame["seed"].nunique()),
        f"k{fast}_success": s,
        f"k{slow}_success": s,
        f"k{fast}_rate": s / n,
        f"k{slow}_rate": s / n,
        "delta_pp": 0.0,
        "ci_low_pp": 0.0,
        "ci_high_pp": 0.0,
        f"discordant_k{fast}_only": 0,
        f"discordant_k{slow}_only": 0,
        "mcnemar_p": 1.0,
        "query_ratio": float("nan"),
    }


def success_row(runs: pd.DataFrame, level: float) -> dict[str, Any]:
    """Episodes, successes, rate, its Wilson interval and the mean final true cost of runs."""
    n, s = len(runs), int(runs["success"].sum())
    lo, hi = stats.wilson_interval(s, n, level)
    return {
        "episodes": n,
        "successes": s,
        "rate": s / n,
        "wilson_low": lo,
        "wilson_high": hi,
        "mean_final_cost": float(np.mean(runs["final_cost"])),
    }


def floor_replan_rows(frame: pd.DataFrame, level: float) -> list[dict[str, Any]]:
    """Figure 5's table for a floor baseline: one row over every episode (group `floor`,
    k = 0), the line a planner's success is read against."""
    return [
        {
            "key": "floor",
            "group": "floor",
            "k": 0,
            "seeds": int(frame["seed"].nunique()),
            **success_row(frame, level),
        }
    ]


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
            rows.append(
                {
                    "key": f"{group} k={int(k)}",  # the paper comparison's row key
                    "group": group,
                    "k": int(k),
                    "seeds": int(runs["seed"].nunique()),
                    **success_row(runs, level),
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


def uncorrected_ratio(hi_rescued: int, hi_n: int, lo_rescued: int, lo_n: int) -> float:
    """The plain rescue-rate ratio high/low, beside the Haldane-Anscombe one: inf where only
    the low group has no rescue, NaN where neither group has one (or a group is empty)."""
    if not hi_n or not lo_n:
        return float("nan")
    hi_rate, lo_rate = hi_rescued / hi_n, lo_rescued / lo_n
    if lo_rate == 0:
        return float("inf") if hi_rate > 0 else float("nan")
    return hi_rate / lo_rate


def _split_row(
    name: str,
    population: str,
    role: str,
    cost: str,
    both: pd.DataFrame,
    split: tuple[Any, Any],
    level: float,
) -> dict[str, Any]:
    """One enrichment row: rescue among the `high` vs the `low` episodes of `both`, the prior
    regret measured under the true cost `cost` (`ours`, or the `official` evaluation's)."""
    high, low = split
    hi, lo = both[high], both[low]
    hi_rescued, lo_rescued = int(hi["rescued"].sum()), int(lo["rescued"].sum())
    ratio, r_lo, r_hi = rescue_ratio(hi_rescued, len(hi), lo_rescued, len(lo), level)
    rescued, regret = both["rescued"], both["prior_regret"]
    return {
        "split": name,
        "population": population,
        "role": role,
        "cost": cost,
        "episodes": len(both),
        "high_n": len(hi),
        "high_rescued": hi_rescued,
        "high_rate": float(hi["rescued"].mean()) if len(hi) else float("nan"),
        "low_n": len(lo),
        "low_rescued": lo_rescued,
        "low_rate": float(lo["rescued"].mean()) if len(lo) else float("nan"),
        "ratio": ratio,
        "ratio_ci_low": r_lo,
        "ratio_ci_high": r_hi,
        "ratio_uncorrected": uncorrected_ratio(hi_rescued, len(hi), lo_rescued, len(lo)),
        "regret_rescued": float(regret[rescued].mean()) if rescued.any() else float("nan"),
        "regret_not_rescued": float(regret[~rescued].mean()) if (~rescued).any() else float("nan"),
    }


def enrichment_rows(
    episodes: pd.DataFrame,
    probe: pd.DataFrame,
    level: float,
    official: pd.DataFrame | None = None,
    fast: int = 1,
    slow: int = 6,
) -> list[dict[str, Any]]:
    """Rescue (success at k=fast, failure at k=slow) among high- vs low-Mirage episodes, by the
    first-plan prior regret. Primary, over the pooled pairs: a median split (high: above the
    median) and the top vs the bottom quartile. Sensitivity rows, fixed in advance because the
    paper states neither its population nor its split: the split by whether the first plan's
    top-1 is wrong (prior regret > 0), over the pooled pairs and over the sweep seed alone,
    and the sweep seed's median split; with `official` (the same probe under the official
    evaluation's cost), its median split and top-1 split over the pooled pairs. Every row has
    the uncorrected ratio beside the Haldane-Anscombe one."""
    paired = pairs(episodes, fast, slow)
    paired["rescued"] = paired["success_fast"] & ~paired["success_slow"]
    both = paired.merge(probe[["seed", "episode", "prior_regret"]])
    sweep = both[both["seed"] == both["seed"].min()]

    def median(part: pd.DataFrame) -> tuple[Any, Any]:
        regret = part["prior_regret"]
        return regret > regret.median(), regret <= regret.median()

    def wrong(part: pd.DataFrame) -> tuple[Any, Any]:
        return part["prior_regret"] > 0, part["prior_regret"] <= 0

    regret = both["prior_regret"]
    quartile = (regret >= regret.quantile(0.75), regret <= regret.quantile(0.25))
    splits = [
        ("median", "pooled", "primary", "ours", both, median(both)),
        ("quartile", "pooled", "primary", "ours", both, quartile),
        ("top1_wrong", "pooled", "sensitivity", "ours", both, wrong(both)),
        ("median", "sweep seed", "sensitivity", "ours", sweep, median(sweep)),
        ("top1_wrong", "sweep seed", "sensitivity", "ours", sweep, wrong(sweep)),
    ]
    if official is not None:
        other = paired.merge(official[["seed", "episode", "prior_regret"]])
        splits += [
            ("median", "pooled", "sensitivity", "official", other, median(other)),
            ("top1_wrong", "pooled", "sensitivity", "official", other, wrong(other)),
        ]
    return [_split_row(*split, level) for split in splits]
