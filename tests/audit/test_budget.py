"""The finite-budget audit on a hand-built pool whose answers are known."""

from __future__ import annotations

import numpy as np
import pandas as pd

from arcbench.audit.budget import anchor_regrets, summary


def _pool() -> pd.DataFrame:
    cost = np.array([0.0, 1.0, 2.0, 3.0])
    return pd.DataFrame(
        {
            "anchor_id": 0,
            "cand_id": range(4),
            "true_cost": cost,
            "useful": True,
            "perfect": cost,  # ranks exactly by cost
            "inverted": -cost,  # ranks exactly against it
        }
    )


def test_known_answers() -> None:
    per = anchor_regrets(
        _pool(), ["perfect", "inverted"], [1, 4], 4000, np.random.default_rng(0)
    ).set_index(["budget", "scorer"])["regret"]
    # B = whole pool: the perfect scorer finds the best, the inverted one the worst
    assert per[(4, "perfect")] == 0.0 and per[(4, "inverted")] == 3.0
    # B = 1: a uniformly random candidate for both, expected regret mean(cost) - min = 1.5
    assert abs(per[(1, "perfect")] - 1.5) < 0.1 and per[(1, "perfect")] == per[(1, "inverted")]


def test_summary_order_check() -> None:
    per = anchor_regrets(_pool(), ["perfect", "inverted"], [2, 3, 4], 500, np.random.default_rng(1))
    rows, holds = summary(per, level=0.95, n_resamples=200, seed=0)
    assert len(rows) == 6 and holds == {"inverted vs perfect": True}
    means = {(r["budget"], r["scorer"]): r["mean_regret"] for r in rows}
    assert means[(2, "perfect")] > means[(3, "perfect")] > means[(4, "perfect")] == 0.0
