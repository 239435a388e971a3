"""Audit summaries on hand-built pools: useful-anchor filtering, seeds, CI, table output."""

from __future__ import annotations

import pyarrow as pa

from arcbench.audit.summaries import summarise
from arcbench.report.writers import to_csv, to_tex


def _pool():
    # 4 anchors x 3 candidates over 2 seeds; anchor 3 is not useful (equal costs)
    scores, costs, anchors = [], [], []
    table = {
        0: ([1, 2, 3], [0.0, 1.0, 2.0], 0),  # perfect: regret 0
        1: ([3, 2, 1], [0.0, 1.0, 2.0], 0),  # inverted: regret 2
        2: ([1, 3, 2], [0.5, 0.0, 1.0], 1),  # regret 0.5
        3: ([1, 2, 3], [1.0, 1.0, 1.0], 1),  # not useful
    }
    for a, (s, c, seed) in table.items():
        anchors.append((a, seed))
        for k in range(3):
            scores.append((a, k, float(s[k])))
            costs.append((a, k, c[k], a != 3))
    return (
        pa.table(
            {
                "anchor_id": [r[0] for r in scores],
                "cand_id": [r[1] for r in scores],
                "score": [r[2] for r in scores],
            }
        ),
        pa.table(
            {
                "anchor_id": [r[0] for r in costs],
                "cand_id": [r[1] for r in costs],
                "true_cost": [r[2] for r in costs],
                "useful": [r[3] for r in costs],
            }
        ),
        pa.table({"anchor_id": [a for a, _ in anchors], "seed": [s for _, s in anchors]}),
    )


def test_summary_counts_useful_anchors_and_seeds() -> None:
    row = summarise(*_pool(), level=0.95, n_resamples=500, seed=0)
    assert row["anchors"] == 4 and row["useful"] == 3
    assert row["mean_top1_regret"] == (0 + 2 + 0.5) / 3
    assert row["wrong_rate"] == 2 / 3 and row["hit@1"] == 1 / 3
    assert row["regret_ci_low"] <= row["mean_top1_regret"] <= row["regret_ci_high"]
    assert row["seeds_positive"].endswith("/2")


def test_csv_and_tex_output() -> None:
    rows = [{"env": "pusht", "value": 0.123456789}]
    assert to_csv(rows) == b"env,value\npusht,0.123457\n"
    tex = to_tex(rows, [("env", "Environment"), ("value", "Value")], "cap").decode()
    assert r"\toprule" in tex and "pusht & 0.123" in tex and r"\bottomrule" in tex
