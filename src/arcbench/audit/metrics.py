"""Per-anchor rankability metrics of a scorer against executed true costs.

Conventions (explicit, because ties are common: zero actions, identical expert replays, and a
constant or collapsed scorer ties everything):
- lower score = preferred; every score must be finite (a NaN or inf is refused, naming the
  anchor and candidate: a NaN compares false with everything, so it would otherwise win or lose
  silently);
- ties in score are broken uniformly at random, and every top-k metric is its *expectation* over
  that tie-break (computed exactly, never sampled). A tie can therefore never help a scorer: a
  constant scorer over C candidates gets Hit@1 = (number of best) / C and the top-1 regret of a
  uniformly random pick, whatever order the candidates are stored in;
- the best candidates are all those attaining the minimum true cost (a tie is a shared best);
- top-1 regret = E[cost(top-1)] - min cost; "wrong" = P(the top-1 pick is not a best), so the
  wrong rate over anchors is an expected rate (0 or 1 on an anchor without a tie at the top);
- Hit@k: P(some best candidate is among the k lowest scores);
- reciprocal rank: E[1 / (position of the first best candidate in score order)];
- pairwise accuracy: over candidate pairs with different true costs, the fraction ordered the
  same way by score; a tied score counts one half;
- Spearman(score, cost) per anchor (average ranks for ties; NaN when either is constant, and
  such anchors are counted, not dropped, by the summaries);
- NDCG with graded relevance (max cost - cost) / (max - min), expected over the tie-break (a
  tied run contributes its mean relevance at each of its positions), normalised by the ideal
  (cost) order; 1 when every candidate costs the same;
- strong Mirage: the top-1 pick lies in the worse half by true cost (its cost rank, 0 = best,
  expected over a tie at the top, >= C / 2) and its regret is in the top quartile of top-1
  regrets of the same group (env, split, case) - computed by `strong_mirage` over a whole group;
- `top1_cand` (shown in figures and family counts) is the tied-top candidate with the lowest
  cand_id: a display choice, which no metric reads.
"""

from __future__ import annotations

from math import comb
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
from scipy import stats as sstats

from arcbench.formats.tables import check_finite


def joined(scores: pa.Table, costs: pa.Table, where: str = "score table") -> pd.DataFrame:
    """Scores and costs on (anchor_id, cand_id); every candidate must have both, and every
    score must be finite (`check_finite`)."""
    check_finite(scores, where)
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


def tie_runs(sorted_scores: np.ndarray) -> list[tuple[int, int]]:
    """(start, end) of each run of equal values in an ascending score vector."""
    edges = np.flatnonzero(np.diff(sorted_scores) != 0) + 1
    starts = np.concatenate([[0], edges])
    return list(zip(starts.tolist(), [*edges.tolist(), len(sorted_scores)], strict=True))


def ndcg(cost_in_score_order: np.ndarray, runs: list[tuple[int, int]] | None = None) -> float:
    """NDCG of a score order, relevance (max - cost) / (max - min); 1 for constant costs. With
    the score's tie `runs`, each run's positions get its mean relevance (the expectation over a
    uniformly random order within the run)."""
    span = cost_in_score_order.max() - cost_in_score_order.min()
    if span == 0:
        return 1.0
    rel = (cost_in_score_order.max() - cost_in_score_order) / span
    ideal = np.sort(rel)[::-1]
    for lo, hi in runs or []:
        rel[lo:hi] = rel[lo:hi].mean()
    discount = 1.0 / np.log2(np.arange(2, rel.size + 2))
    return float((rel * discount).sum() / (ideal * discount).sum())


def expected_hit(best: np.ndarray, runs: list[tuple[int, int]], k: int) -> float:
    """P(some best candidate is among the first k) when each tie run is randomly ordered;
    `best` flags the best candidates in score order."""
    miss = 1.0
    for lo, hi in runs:
        if lo >= k:
            break
        size, n_best, taken = hi - lo, int(best[lo:hi].sum()), min(k - lo, hi - lo)
        miss *= comb(size - n_best, taken) / comb(size, taken)
    return 1.0 - miss


def expected_rr(best: np.ndarray, runs: list[tuple[int, int]]) -> float:
    """E[1 / position of the first best] when each tie run is randomly ordered: within the
    first run holding b of its g candidates as best, the first best is at offset j with
    probability C(g - j, b - 1) / C(g, b)."""
    for lo, hi in runs:
        size, n_best = hi - lo, int(best[lo:hi].sum())
        if n_best:
            return sum(
                comb(size - j, n_best - 1) / comb(size, n_best) / (lo + j)
                for j in range(1, size - n_best + 2)
            )
    return 0.0


def per_anchor(frame: pd.DataFrame, ks: tuple[int, ...] = (1, 3)) -> pd.DataFrame:
    """One row per anchor: useful, top1_regret, wrong, hit@k, rr, pairwise_acc, spearman,
    ndcg (each an expectation over a random tie-break, see the module docstring), the displayed
    top-1 pick (`top1_cand`) and its expected cost rank (for `strong_mirage`)."""
    rows = []
    for anchor_id, group in frame.groupby("anchor_id", sort=True):
        score_all, cost_all = group["score"].to_numpy(), group["true_cost"].to_numpy()
        order = np.lexsort((group["cand_id"].to_numpy(), score_all))
        cost, runs = cost_all[order], tie_runs(score_all[order])
        best = cost.min()
        is_best = cost == best
        top = slice(*runs[0])
        regret = float(cost[top].mean() - best)
        constant = np.ptp(score_all) == 0 or np.ptp(cost_all) == 0
        better = (cost_all[None, :] < cost[top][:, None]).sum(axis=1)  # strictly better, per tie
        row = {
            "anchor_id": anchor_id,
            "useful": bool(group["useful"].iloc[0]),
            "n_candidates": len(cost),
            "top1_cand": int(group["cand_id"].to_numpy()[order[0]]),
            "top1_regret": regret,
            "wrong": float((~is_best[top]).mean()),
            "rr": expected_rr(is_best, runs),
            "pairwise_acc": pairwise_accuracy(score_all, cost_all),
            "spearman": float("nan")
            if constant
            else float(sstats.spearmanr(score_all, cost_all).statistic),
            "ndcg": ndcg(cost, runs),
            "top1_cost_rank": float(better.mean()),
        }
        for k in ks:
            row[f"hit@{k}"] = expected_hit(is_best, runs, k)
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
