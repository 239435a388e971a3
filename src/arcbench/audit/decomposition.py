"""Where a scorer's rank signal lives: between candidate families or within them.

A global score-cost correlation can come entirely from families (e.g. every `zero_action`
candidate scored low and costing much) while the order *inside* each family is chance. Two
numbers separate the two, per anchor and then averaged over anchors:

- family-mean Spearman: candidates collapsed to their family's mean score and mean true cost,
  Spearman across families (NaN where fewer than three families or constant means; counted);
- within-family concordance: pairwise accuracy over candidate pairs of the same family only
  (`arcbench.audit.metrics.pair_agreement`; 0.5 = no signal).

The dominant top-pick family is the family of each anchor's top-1 pick, counted over anchors.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
from scipy import stats as sstats

from arcbench.audit import metrics


def with_families(frame: pd.DataFrame, candidates: pa.Table) -> pd.DataFrame:
    """The joined score/cost frame with each candidate's family."""
    families = candidates.select(["anchor_id", "cand_id", "family"]).to_pandas()
    return frame.merge(families, on=["anchor_id", "cand_id"], how="left", validate="1:1")


def _within_family(group: pd.DataFrame) -> tuple[float, int]:
    """Summed agreement and count of same-family pairs with different costs."""
    parts = [
        metrics.pair_agreement(fam["score"].to_numpy(), fam["true_cost"].to_numpy())
        for _, fam in group.groupby("family", sort=True)
    ]
    return sum(a for a, _ in parts), sum(n for _, n in parts)


def decompose(frame: pd.DataFrame) -> dict[str, Any]:
    """Family-mean Spearman and within-family concordance over the anchors of `frame` (which
    must carry `family`)."""
    fam_rho, within = [], []
    for _, group in frame.groupby("anchor_id", sort=True):
        means = group.groupby("family", sort=True)[["score", "true_cost"]].mean()
        if len(means) >= 3 and np.ptp(means["score"]) > 0 and np.ptp(means["true_cost"]) > 0:
            fam_rho.append(float(sstats.spearmanr(means["score"], means["true_cost"]).statistic))
        else:
            fam_rho.append(float("nan"))
        agree, pairs = _within_family(group)
        within.append(agree / pairs if pairs else float("nan"))
    fam_rho_a, within_a = np.array(fam_rho), np.array(within)
    return {
        "family_mean_spearman": float(np.nanmean(fam_rho_a))
        if np.isfinite(fam_rho_a).any()
        else float("nan"),
        "family_mean_spearman_undefined": int(np.isnan(fam_rho_a).sum()),
        "within_family_concordance": float(np.nanmean(within_a))
        if np.isfinite(within_a).any()
        else float("nan"),
        "within_family_undefined": int(np.isnan(within_a).sum()),
    }


def top_pick_families(per: pd.DataFrame, candidates: pa.Table) -> pd.Series:
    """Family of each anchor's top-1 pick, counted, most frequent first (ties by name)."""
    families = candidates.select(["anchor_id", "cand_id", "family"]).to_pandas()
    picks = per[["anchor_id", "top1_cand"]].merge(
        families, left_on=["anchor_id", "top1_cand"], right_on=["anchor_id", "cand_id"]
    )
    counts = picks["family"].value_counts()
    return counts.sort_index().sort_values(ascending=False, kind="stable")


def dominant(counts: pd.Series, anchors: int) -> str:
    """`family (n/N)` of the most frequent top-pick family, and the runner-up beside it."""
    parts = [f"{fam} ({n}/{anchors})" for fam, n in counts.head(2).items()]
    return " / ".join(parts)


def family_rows(scores: pa.Table, costs: pa.Table, candidates: pa.Table) -> dict[str, Any]:
    """The decomposition of one score table over its (useful) anchors, with the global mean
    per-anchor Spearman beside it and the dominant top-pick family."""
    frame = with_families(metrics.joined(scores, costs), candidates)
    per = metrics.per_anchor(frame)
    keep = set(per.loc[per["useful"], "anchor_id"])
    per, frame = per[per["anchor_id"].isin(keep)], frame[frame["anchor_id"].isin(keep)]
    counts = top_pick_families(per, candidates)
    return {
        "anchors": len(per),
        "spearman": float(per["spearman"].mean()),
        **decompose(frame),
        "dominant_top_pick_family": counts.index[0] if len(counts) else None,
        "dominant_count": int(counts.iloc[0]) if len(counts) else 0,
        "top_pick_families": dominant(counts, len(per)),
    }
