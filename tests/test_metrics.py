"""Per-anchor metrics on hand-built anchors: a perfect ranking, an inverted one, and ties."""

from __future__ import annotations

import pyarrow as pa

from arcbench.metrics import joined, per_anchor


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
    # tied scores 0.5/0.5: the lower cand_id (0, cost 1) is the pick; cands 1 and 2 share the best
    assert out.loc[2, "top1_regret"] == 1.0 and not out.loc[2, "hit@1"] and out.loc[2, "hit@3"]
