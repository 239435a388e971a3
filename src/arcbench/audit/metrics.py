"""Per-anchor rankability metrics of a scorer against executed true costs.

Conventions (explicit, because ties are common: zero actions, identical expert replays):
- lower score = preferred; the top-1 pick is the lowest score, ties broken by the lowest cand_id;
- the best candidates are all those attaining the minimum true cost (a tie is a shared best);
- top-1 regret = cost(top-1) - min cost; an anchor is "wrong" when that regret is > 0;
- Hit@k: some best candidate is among the k lowest scores (same tie-break);
- reciprocal rank: 1 / (position of the first best candidate in score order);
- pairwise accuracy: over candidate pairs with different true costs, the fraction ordered the
  same way by score; a tied score counts one half;
- Spearman(score, cost) per anchor (average ranks for ties; NaN when either is constant, and
  such anchors are counted, not dropped, by the summaries);
- NDCG with graded relevance (max cost - cost) / (max - min) in score order, normalised by the
  ideal (cost) order; 1 when every candidate costs the same;
- strong Mirage: the top-1 pick lies in the worse half by true cost (its cost rank, 0 = best,
  >= C / 2) and its regret is in the top quartile of top-1 regrets of the same group (env,
  split, case) - computed by `strong_mirage` over a whole group.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
from scipy import stats as sstats


def joined(scores: pa.Table, costs: pa.Table) -> pd.DataFrame:
    """Scores and costs on (anchor_id, cand_id); every candidate must have both."""
    left = scores.select(["anchor_id", "cand_id", "score"]).to_pandas()
    right = costs.select(["anchor_id", "cand_id", "true_cost", "useful"]).to_pandas()
    frame = left.merge(right, on=["anchor_id", "cand_id"], how="outer", indicator=True)
    if (frame["_merge"] != "both").any():
        bad = (
            frame.loc[frame["_merge"] != "both", ["anchor_id", "cand_id"]]
            .head(3)
            .to_dict("records")
        )
        raise ValueError(f"scores and costs cover different candidates, e.g. {bad}")
    return frame.drop(columns="_merge").sort_values(["anchor_id", "cand_id"], kind="stable")


def pair_agreement(score: np.ndarray, cost: np.ndarray) -> tuple[float, int]:
    """(summed agreement, count) over candidate pairs with different costs: 1 when the scores
    order a pair the same way, 1/2 for a tied score."""
    ds = np.sign(score[:, None] - score[None, :])
    dc = np.sign(cost[:, None] - cost[None, :])
    upper = np.triu(np.ones(dc.shape, dtype=bool), k=1) & (dc != 0)
    agree = np.where(ds[upper] == 0, 0.5, (ds[upper] == dc[upper]).astype(float))
    return float(agree.sum()), int(upper.sum())


def pairwise_accuracy(score: np.ndarray, cost: np.ndarray) -> float:
    """Fraction of pairs with different costs that the scores order the same way (ties: 1/2)."""
    agree, pairs = pair_agreement(score, cost)
    return agree / pairs if pairs else float("nan")


def ndcg(cost_in_score_order: np.ndarray) -> float:
    """NDCG of a score order, relevance (max - cost) / (max - min); 1 for constant costs."""
    span = cost_in_score_order.max() - cost_in_score_order.min()
    if span == 0:
        return 1.0
    rel = (cost_in_score_order.max() - cost_in_score_order) / span
    discount = 1.0 / np.log2(np.arange(2, rel.size + 2))
    return float((rel * discount).sum() / (np.sort(rel)[::-1] * discount).sum())


def per_anchor(frame: pd.DataFrame, ks: tuple[int, ...] = (1, 3)) -> pd.DataFrame:
    """One row per anchor: useful, top1_regret, wrong, hit@k, rr, pairwise_acc, spearman,
    ndcg, the top-1 pick (`top1_cand`) and its cost rank (for `strong_mirage`)."""
    rows = []
    for anchor_id, group in frame.groupby("anchor_id", sort=True):
        score_all, cost_all = group["score"].to_numpy(), group["true_cost"].to_numpy()
        order = np.lexsort((group["cand_id"].to_numpy(), score_all))
        cost = cost_all[order]
        best = cost.min()
        regret = float(cost[0] - best)
        constant = np.ptp(score_all) == 0 or np.ptp(cost_all) == 0
        row = {
            "anchor_id": anchor_id,
            "useful": bool(group["useful"].iloc[0]),
            "n_candidates": len(cost),
            "top1_cand": int(group["cand_id"].to_numpy()[order[0]]),
            "top1_regret": regret,
            "wrong": regret > 0,
            "rr": 1.0 / (1 + int(np.flatnonzero(cost == best)[0])),
            "pairwise_acc": pairwise_accuracy(score_all, cost_all),
            "spearman": float("nan")
            if constant
            else float(sstats.spearmanr(score_all, cost_all).statistic),
            "ndcg": ndcg(cost),
            "top1_cost_rank": int((cost_all < cost[0]).sum()),  # candidates strictly better
        }
        for k in ks:
            row[f"hit@{k}"] = bool((cost[:k] == best).any())
        rows.append(row)
    return pd.DataFrame(rows)


def strong_mirage(anchors: pd.DataFrame) -> pd.Series:
    """Per anchor of one group (env, split, case): the top-1 pick in the worse half by true cost
    and its regret in the group's top quartile of top-1 regrets."""
    worse_half = anchors["top1_cost_rank"] >= anchors["n_candidates"] / 2
    top_quartile = anchors["top1_regret"] >= anchors["top1_regret"].quantile(0.75)
    return worse_half & top_quartile & (anchors["top1_regret"] > 0)


# table key -> per-anchor column (`per_anchor`) of every rank metric a summary averages
RANK_MEANS = {
    "mean_top1_regret": "top1_regret",
    "wrong_rate": "wrong",
    "hit@1": "hit@1",
    "hit@3": "hit@3",
    "mrr": "rr",
    "pairwise_acc": "pairwise_acc",
    "spearman": "spearman",
    "ndcg": "ndcg",
}


def useful_means(per: pd.DataFrame, columns: dict[str, str] = RANK_MEANS) -> dict[str, Any]:
    """Anchor counts and the means over the *useful* anchors of the per-anchor `columns`
    (table key -> column), the one place a summary decides which anchors count. A metric that is
    undefined on an anchor (NaN: Spearman of constant scores) is left out of its mean."""
    useful = per[per["useful"]]
    return {
        "anchors": len(per),
        "useful": len(useful),
        **{key: float(useful[col].mean()) for key, col in columns.items()},
    }
