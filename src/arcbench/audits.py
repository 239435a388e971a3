"""Audit summaries: a scorer's per-anchor metrics over a pool, with uncertainty, as table rows.

Summaries are over *useful* anchors (max - min true cost > tau); the number of anchors that are
not useful is reported beside them, never silently dropped. Per-anchor Spearman is averaged over
anchors where it is defined (constant scores or costs give NaN), and how many that were is kept.
"""

from __future__ import annotations

from typing import Any

import pyarrow as pa

from arcbench import metrics, stats


def summarise(
    scores: pa.Table, costs: pa.Table, anchors: pa.Table, level: float, n_resamples: int, seed: int
) -> dict[str, Any]:
    """One table row: counts, seeds positive, mean top-1 regret with its bootstrap CI, and the
    rank metrics, over the useful anchors."""
    per = metrics.per_anchor(metrics.joined(scores, costs))
    per = per.merge(anchors.select(["anchor_id", "seed"]).to_pandas(), on="anchor_id", how="left")
    per["strong_mirage"] = metrics.strong_mirage(per)
    useful = per[per["useful"]]
    if useful.empty:
        raise ValueError(
            "no useful anchors: every anchor's candidates have (nearly) equal true costs"
        )
    lo, hi = stats.paired_bootstrap_ci(useful["top1_regret"].to_numpy(), level, n_resamples, seed)
    positive, n_seeds = stats.seeds_positive(
        useful["top1_regret"].to_numpy(), useful["seed"].to_numpy(), level, n_resamples, seed
    )
    return {
        "anchors": len(per),
        "useful": len(useful),
        "seeds_positive": f"{positive}/{n_seeds}",
        "mean_top1_regret": useful["top1_regret"].mean(),
        "regret_ci_low": lo,
        "regret_ci_high": hi,
        "wrong_rate": useful["wrong"].mean(),
        "hit@1": useful["hit@1"].mean(),
        "hit@3": useful["hit@3"].mean(),
        "mrr": useful["rr"].mean(),
        "pairwise_acc": useful["pairwise_acc"].mean(),
        "spearman": useful["spearman"].mean(),
        "spearman_undefined": int(useful["spearman"].isna().sum()),
        "ndcg": useful["ndcg"].mean(),
        "strong_mirage_rate": useful["strong_mirage"].mean(),
    }
