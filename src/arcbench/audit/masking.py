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
