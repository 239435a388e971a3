"""The closed-loop gap's statistics (the paper's section 5.2): each planner's success against raw
CEM on the same paired episodes, and the probe's agreement with the world model on the online
candidate sets.

Raw CEM runs every episode another planner runs, so each comparison is paired: success rates
on the shared (seed, episode) pairs, the exact McNemar test on the discordant ones. The online
agreement pools every CEM iteration of a planner's episodes: the mean Spearman correlation of
the probe's and the world model's costs over the sampled set (iterations whose set has constant
costs have no correlation; they are counted, not averaged), and the share of iterations in
which both pick the same sample, beside the chance rate of two unrelated orderings (one in the
set's size).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from arcbench.audit import stats
from arcbench.formats.tables import RAW_PLANNER as RAW

PAIRED = (
    "raw_successes",
    "raw_rate",
    "delta_pp",
    "discordant_planner_only",
    "discordant_raw_only",
    "mcnemar_p",
)


def _agreement(frame: pd.DataFrame) -> dict[str, Any]:
    rho = np.concatenate([np.asarray(v, dtype=float) for v in frame["spearman"]])
    agree = np.concatenate([np.asarray(v, dtype=float) for v in frame["argmin_agree"]])
    defined = rho[np.isfinite(rho)]
    return {
        "iterations": len(rho),
        "spearman_mean": float(defined.mean()) if len(defined) else float("nan"),
        "spearman_undefined": int(len(rho) - len(defined)),
        "argmin_agreement_pct": 100 * float(agree.mean()),
        # what two independent orderings would agree on: one sample in `samples`
        "argmin_chance_pct": 100 * len(rho) / float(frame["planner_queries"].sum()),
    }


def _paired(frame: pd.DataFrame, raw: pd.DataFrame) -> dict[str, Any]:
    cols = ["seed", "episode", "success"]
    both = frame[cols].merge(
        raw[cols], on=["seed", "episode"], suffixes=("", "_raw"), validate="one_to_one"
    )
    if len(both) != len(frame):
        raise ValueError(f"{len(frame) - len(both)} episodes have no raw-CEM partner")
    a, b = both["success"].to_numpy(bool), both["success_raw"].to_numpy(bool)
    only, raw_only = int((a & ~b).sum()), int((~a & b).sum())
    return {
        "raw_successes": int(b.sum()),
        "raw_rate": float(b.mean()),
        "delta_pp": 100 * float(a.mean() - b.mean()),
        "discordant_planner_only": only,
        "discordant_raw_only": raw_only,
        "mcnemar_p": stats.mcnemar_exact(only, raw_only),
    }


def gap_rows(frames: dict[str, pd.DataFrame], level: float) -> list[dict[str, Any]]:
    """A row per planner (raw first, then by probe weight): success with its Wilson interval,
    the paired comparison with raw CEM (empty on raw's own row) and the online agreement."""
    if RAW not in frames:
        raise ValueError(f"the gap study has no '{RAW}' planner; planners: {sorted(frames)}")
    rows = []
    for name in sorted(frames, key=lambda p: (p != RAW, float(frames[p]["weight"].iloc[0]))):
        frame = frames[name]
        n, s = len(frame), int(frame["success"].sum())
        lo, hi = stats.wilson_interval(s, n, level)
        paired = _paired(frame, frames[RAW]) if name != RAW else {}
        rows.append(
            {
                "method": name,
                "weight": float(frame["weight"].iloc[0]),
                "seeds": int(frame["seed"].nunique()),
                "episodes": n,
                "successes": s,
                "rate": s / n,
                "wilson_low": lo,
                "wilson_high": hi,
                "mean_final_cost": float(frame["final_cost"].mean()),
                **{k: paired.get(k, np.nan) for k in PAIRED},
                **_agreement(frame),
            }
        )
    return rows
