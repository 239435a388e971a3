"""Per-anchor metrics on hand-built anchors: a perfect ranking, an inverted one, and ties."""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pytest

from arcbench.audit.metrics import joined, per_anchor, strong_mirage
from arcbench.formats.tables import NonFiniteScores


def _tables(scores: dict[int, list[float]], costs: dict[int, list[float]]):
    rows = [(a, c) for a in sorted(scores) for c in range(len(scores[a]))]
    s = pa.table(
        {
            "anchor_id": [a for a, _ in rows],
            "cand_id": [c for _, c in rows],
            "score": [scores[a][c] for a, c in rows],
        }
    )
    k = pa.table(
        {
            "anchor_id": [a for a, _ in rows],
            "cand_id": [c for _, c in rows],
            "true_cost": [costs[a][c] for a, c in rows],
            "useful": [True for _ in rows],
        }
    )
    return s, k


def test_perfect_inverted_and_tied_rankings() -> None:
    scores = {0: [1.0, 2.0, 3.0, 4.0], 1: [4.0, 3.0, 2.0, 1.0], 2: [0.5, 0.5, 2.0, 3.0]}
    costs = {0: [0.0, 1.0, 2.0, 3.0], 1: [0.0, 1.0, 2.0, 3.0], 2: [1.0, 0.0, 0.0, 5.0]}
    out = per_anchor(joined(*_tables(scores, costs))).set_index("anchor_id")
    # perfect: top-1 is the best
    assert out.loc[0, "top1_regret"] == 0.0 and not out.loc[0, "wrong"] and out.loc[0, "hit@1"]
    # inverted: top-1 is the worst (regret 3), the best is ranked last (not in the top 3)
    assert out.loc[1, "top1_regret"] == 3.0 and out.loc[1, "wrong"] and not out.loc[1, "hit@3"]
    # tied scores 0.5/0.5 over costs 1 and 0: a random pick, so regret, wrong and Hit@1 are 1/2
    assert out.loc[2, "top1_regret"] == 0.5 and out.loc[2, "wrong"] == 0.5
    assert out.loc[2, "hit@1"] == 0.5 and out.loc[2, "hit@3"] == 1.0
    assert out.loc[2, "rr"] == 0.75  # first best at 1 or 2 with probability 1/2 each


def test_rank_metrics_on_perfect_and_inverted_anchors() -> None:
    scores = {0: [1.0, 2.0, 3.0, 4.0], 1: [4.0, 3.0, 2.0, 1.0]}
    costs = {0: [0.0, 1.0, 2.0, 3.0], 1: [0.0, 1.0, 2.0, 3.0]}
    out = per_anchor(joined(*_tables(scores, costs))).set_index("anchor_id")
    assert (
        out.loc[0, "rr"] == 1.0
        and out.loc[0, "pairwise_acc"] == 1.0
        and out.loc[0, "spearman"] == 1.0
    )
    assert out.loc[0, "ndcg"] == 1.0
    assert (
        out.loc[1, "rr"] == 0.25
        and out.loc[1, "pairwise_acc"] == 0.0
        and out.loc[1, "spearman"] == -1.0
    )
    assert out.loc[1, "ndcg"] < 1.0 and out.loc[1, "top1_cost_rank"] == 3


def test_score_ties_count_half_in_pairwise_accuracy_and_constant_spearman_is_nan() -> None:
    out = per_anchor(joined(*_tables({0: [1.0, 1.0]}, {0: [0.0, 1.0]})))
    assert out.loc[0, "pairwise_acc"] == 0.5 and np.isnan(out.loc[0, "spearman"])


def test_strong_mirage_needs_worse_half_and_top_quartile_regret() -> None:
    # four anchors of 4 candidates; regrets 0, 1, 2, 3 with top-1 cost ranks 0, 1, 2, 3
    scores = {a: [1.0, 2.0, 3.0, 4.0] for a in range(4)}
    costs = {a: [float(a), 0.0, 0.5, 0.7] if a else [0.0, 1.0, 2.0, 3.0] for a in range(4)}
    anchors = per_anchor(joined(*_tables(scores, costs)))
    mirage = strong_mirage(anchors)
    # anchor 3: cost 3 > all others (rank 3 >= 2) and the largest regret -> Mirage;
    # anchor 2: rank 3 but regret 2 is below the 75th percentile of (0, 1, 2, 3) = 2.25
    assert mirage.tolist() == [False, False, False, True]


def test_a_constant_scorer_gets_the_audit_of_a_random_pick() -> None:
    """The defect this rule closes: ties broken by cand_id handed a constant scorer Hit@1 = 1
    whenever the best candidate was stored first."""
    costs = {0: [float(c) for c in range(32)], 1: [float(31 - c) for c in range(32)]}
    out = per_anchor(joined(*_tables({a: [0.0] * 32 for a in costs}, costs)))
    for _, row in out.iterrows():  # the same, whichever end the best is stored at
        assert row["hit@1"] == pytest.approx(1 / 32) and row["hit@3"] == pytest.approx(3 / 32)
        assert row["top1_regret"] == pytest.approx(15.5) and row["wrong"] == pytest.approx(31 / 32)
        assert row["rr"] == pytest.approx(sum(1 / k for k in range(1, 33)) / 32)
        discount = 1 / np.log2(np.arange(2, 34))
        ideal = ((31 - np.arange(32)) / 31 * discount).sum()
        assert row["ndcg"] == pytest.approx(0.5 * discount.sum() / ideal)  # mean relevance 1/2
        assert row["pairwise_acc"] == 0.5 and np.isnan(row["spearman"])


def test_hit_at_k_over_a_partly_included_tie_run() -> None:
    # scores: one clear top (a worse candidate), then a run of 4 ties holding 1 best; Hit@3 takes
    # 2 of the 4 tied: P(the best is among them) = 1 - C(3, 2) / C(4, 2) = 1/2
    out = per_anchor(joined(*_tables({0: [0.0, 1.0, 1.0, 1.0, 1.0]}, {0: [2.0, 0.0, 3, 3, 3]})))
    assert out.loc[0, "hit@1"] == 0.0 and out.loc[0, "hit@3"] == pytest.approx(0.5)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_scores_are_refused_naming_the_first(bad: float) -> None:
    scores, costs = _tables({0: [1.0, 2.0], 1: [bad, 0.5]}, {0: [0.0, 1.0], 1: [0.0, 1.0]})
    with pytest.raises(
        NonFiniteScores, match=r"mine.parquet: 1 of 4 values .* anchor_id 1, cand_id 0"
    ):
        joined(scores, costs, "mine.parquet")
