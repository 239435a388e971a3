"""Audit summaries: a scorer's per-anchor metrics over a pool, with uncertainty, as table rows.

Summaries are over *useful* anchors (max - min true cost > tau); the number of anchors that are
not useful is reported beside them, never silently dropped. Per-anchor Spearman is averaged over
anchors where it is defined (constant scores or costs give NaN), and how many that were is kept.
"""

from __future__ import annotations

from typing import Any

import pandas as pd
import pyarrow as pa

from arcbench.audit import metrics, stats
from arcbench.formats import tables


def anchor_metrics(scores: pa.Table, costs: pa.Table, anchors: pa.Table) -> pd.DataFrame:
    """Per-anchor metrics of one score table, with each anchor's seed and strong-Mirage flag
    (the pool is one env/split/case group)."""
    per = metrics.per_anchor(metrics.joined(scores, costs))
    per = per.merge(anchors.select(["anchor_id", "seed"]).to_pandas(), on="anchor_id", how="left")
    per["strong_mirage"] = metrics.strong_mirage(per)
    return per


def summarise(
    scores: pa.Table, costs: pa.Table, anchors: pa.Table, level: float, n_resamples: int, seed: int
) -> dict[str, Any]:
    """One table row: counts, seeds positive, mean top-1 regret with its bootstrap CI, and the
    rank metrics, over the useful anchors."""
    return summarise_anchors(anchor_metrics(scores, costs, anchors), level, n_resamples, seed)


def summarise_anchors(
    per: pd.DataFrame, level: float, n_resamples: int, seed: int
) -> dict[str, Any]:
    """`summarise` from per-anchor metrics (`anchor_metrics`)."""
    useful = per[per["useful"]]
    if useful.empty:
        raise ValueError(
            "no useful anchors: every anchor's candidates have (nearly) equal true costs"
        )
    regret = useful["top1_regret"].to_numpy()
    lo, hi = stats.paired_bootstrap_ci(regret, level, n_resamples, seed)
    positive, n_seeds = stats.seeds_positive(
        regret, useful["seed"].to_numpy(), level, n_resamples, seed
    )
    means = metrics.useful_means(per)
    return {
        "anchors": means["anchors"],
        "useful": means["useful"],
        "seeds_positive": f"{positive}/{n_seeds}",
        "mean_top1_regret": means["mean_top1_regret"],
        "regret_ci_low": lo,
        "regret_ci_high": hi,
        **{k: means[k] for k in ("wrong_rate", "hit@1", "hit@3", "mrr", "pairwise_acc")},
        "spearman": means["spearman"],
        "spearman_undefined": int(useful["spearman"].isna().sum()),
        "ndcg": means["ndcg"],
        "strong_mirage_anchors": int(useful["strong_mirage"].sum()),
        "strong_mirage_rate": float(useful["strong_mirage"].mean()),
    }


def model_label(scores: pa.Table) -> str:
    """Who made a score table: model name, its source, the predictor's sha256 prefix, scorer."""
    meta = {k.decode(): v.decode() for k, v in (scores.schema.metadata or {}).items()}
    return (
        f"{meta['model_name']} ({meta['model_source']}, predictor "
        f"{meta['model_predictor_sha256'][:8]}) + {meta['scorer']}"
    )


def interval_cell(mean: float, low: float, high: float) -> str:
    """`mean [lo, hi]`, as the paper's tables print an estimate with its interval."""
    return f"{mean:.3f} [{low:.3f}, {high:.3f}]"


def regret_cell(row: dict[str, Any]) -> str:
    """The mean top-1 regret of a summary row with its CI (`interval_cell`)."""
    return interval_cell(row["mean_top1_regret"], row["regret_ci_low"], row["regret_ci_high"])


def summarise_entry(entry: dict[str, str], settings: dict[str, Any]) -> tuple[pa.Table, dict]:
    """`summarise` of one table entry (paths of its scores, costs and anchors), with the audit
    settings of config (`level`, `resamples`, `seed`); returns the score table too (its metadata
    names the model)."""
    scores = tables.read("scores", entry["scores"])
    row = summarise(
        scores,
        tables.read("costs", entry["costs"]),
        tables.read("anchors", entry["anchors"]),
        settings["level"],
        settings["resamples"],
        settings["seed"],
    )
    return scores, row
