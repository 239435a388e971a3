"""Table 2 under the official cost beside ours: changed bests and paired metrics."""

from __future__ import annotations

import numpy as np
import pyarrow as pa
from test_cost_definitions import pool

from arcbench.audit.cost_sensitivity import sensitivity
from arcbench.formats import tables

SETTINGS = {"level": 0.95, "resamples": 1000, "seed": 0}


def test_sensitivity_counts_changed_bests_and_pairs_the_metrics() -> None:
    """Anchor 0: the official cost reverses our order (its best changes, our top-1 pick turns
    wrong); anchor 1: same best under both."""
    goals = {0: [0.0, 0.0], 1: [0.0, 0.0]}
    terminals = {a: [[0.0, 0.0]] * 3 for a in goals}
    _, costs = pool({0: [0.0, 1.0, 2.0], 1: [0.0, 1.0, 2.0]}, goals, terminals)
    scores = pa.table(
        {"anchor_id": [0, 0, 0, 1, 1, 1], "cand_id": [0, 1, 2] * 2, "score": [1.0, 2.0, 3.0] * 2}
    )
    official = pa.table(
        {
            "anchor_id": [0, 0, 0, 1, 1, 1],
            "cand_id": [0, 1, 2] * 2,
            "official_cost": [2.0, 1.0, 0.0, 0.0, 5.0, 9.0],
            "useful": [True] * 6,
        },
        schema=tables.SCHEMAS["official_costs"],
    )
    rows = {r["metric"]: r for r in sensitivity(scores, costs, official, SETTINGS)}
    assert set(rows) == {"regret", "wrong_rate", "hit@1"}
    wrong = rows["wrong_rate"]
    assert (wrong["useful"], wrong["useful_official"], wrong["best_changed"]) == (2, 2, 0.5)
    assert (wrong["ours"], wrong["official"], wrong["diff"]) == (0.0, 0.5, 0.5)
    assert wrong["diff_ci_low"] == 0.0 and wrong["diff_ci_high"] == 1.0
    assert (rows["hit@1"]["ours"], rows["hit@1"]["official"]) == (1.0, 0.5)
    assert rows["regret"]["official"] == 1.0 and np.isnan(rows["regret"]["diff"])
