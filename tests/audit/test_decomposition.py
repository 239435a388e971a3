"""Family decomposition on a hand-built anchor whose answer is known."""

from __future__ import annotations

import pandas as pd
import pyarrow as pa

from arcbench.audit.decomposition import decompose, dominant, family_rows, top_pick_families


def _frame() -> pd.DataFrame:
    # families a < b < c by both mean score and mean cost (between-family signal perfect),
    # but inside each family the score order is the reverse of the cost order
    rows = [
        ("a", 1.0, 0.1), ("a", 2.0, 0.0),
        ("b", 3.0, 1.1), ("b", 4.0, 1.0),
        ("c", 5.0, 2.1), ("c", 6.0, 2.0),
    ]  # fmt: skip
    return pd.DataFrame(
        {
            "anchor_id": 0,
            "cand_id": range(6),
            "family": [r[0] for r in rows],
            "score": [r[1] for r in rows],
            "true_cost": [r[2] for r in rows],
            "useful": True,
        }
    )


def test_between_family_signal_with_inverted_within_family_order() -> None:
    out = decompose(_frame())
    assert out["family_mean_spearman"] == 1.0
    assert out["within_family_concordance"] == 0.0
    assert out["family_mean_spearman_undefined"] == out["within_family_undefined"] == 0


def test_two_families_give_an_undefined_family_spearman() -> None:
    frame = _frame()
    out = decompose(frame[frame["family"] != "c"])
    assert out["family_mean_spearman_undefined"] == 1


def test_top_pick_families_and_rows() -> None:
    frame = _frame()
    candidates = pa.table(
        {"anchor_id": frame["anchor_id"], "cand_id": frame["cand_id"], "family": frame["family"]}
    )
    scores = pa.table(frame[["anchor_id", "cand_id", "score"]])
    costs = pa.table(frame[["anchor_id", "cand_id", "true_cost", "useful"]])
    row = family_rows(scores, costs, candidates)
    assert row["dominant_top_pick_family"] == "a" and row["dominant_count"] == 1
    assert row["top_pick_families"] == "a (1/1)"
    per = pd.DataFrame({"anchor_id": [0, 1, 2], "top1_cand": [0, 2, 3]})
    three = pa.table(
        {"anchor_id": [0, 1, 2, 2], "cand_id": [0, 2, 3, 4], "family": ["z", "b", "b", "a"]}
    )
    counts = top_pick_families(per, three)
    assert list(counts.items()) == [("b", 2), ("z", 1)]
    assert dominant(counts, 3) == "b (2/3) / z (1/3)"
