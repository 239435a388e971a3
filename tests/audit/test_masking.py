"""Table 6's statistics against a hand computation: paired counts, McNemar, the bootstrap."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sstats

from arcbench.audit.masking import (
    diagnosis_rows,
    enrichment_rows,
    masking_row,
    replan_rows,
    rescue_ratio,
)


def _episodes() -> pd.DataFrame:
    # 10 paired episodes: k=1 wins 6, k=6 wins 2; discordant: 5 k1-only, 1 k6-only
    k1 = [1, 1, 1, 1, 1, 1, 0, 0, 0, 0]
    k6 = [0, 0, 0, 0, 0, 1, 1, 0, 0, 0]
    rows = []
    for i, (a, b) in enumerate(zip(k1, k6, strict=True)):
        for k, won, queries in ((1, a, 60), (6, b, 10), (2, a, 30)):
            rows.append({"seed": i // 5, "episode": i % 5, "k": k, "success": bool(won),
                         "planner_queries": queries, "final_cost": 0.5})  # fmt: skip
    return pd.DataFrame(rows)


def test_masking_row_by_hand() -> None:
    row = masking_row(_episodes(), 0.95, 4000, 0)
    assert (row["pairs"], row["k1_success"], row["k6_success"]) == (10, 6, 2)
    assert row["delta_pp"] == pytest.approx(40.0)
    assert (row["discordant_k1_only"], row["discordant_k6_only"]) == (5, 1)
    assert row["mcnemar_p"] == pytest.approx(2 * sstats.binom.cdf(1, 6, 0.5))  # exact, two-sided
    assert row["ci_low_pp"] < 40.0 < row["ci_high_pp"] and row["query_ratio"] == 6.0
    diffs = np.array([1, 1, 1, 1, 1, 0, -1, 0, 0, 0], dtype=float)
    rng = np.random.default_rng(0)
    means = diffs[rng.integers(0, 10, size=(1000, 10))].mean(axis=1)
    assert abs(row["ci_low_pp"] - 100 * np.quantile(means, 0.025)) < 5  # a percentile bootstrap


def test_replan_rows_sweep_the_first_seed_and_pool_the_extremes() -> None:
    rows = replan_rows(_episodes(), 0.95)
    sweep = [r for r in rows if r["group"] == "sweep"]
    assert [r["k"] for r in sweep] == [1, 2, 6] and all(r["seeds"] == 1 for r in sweep)
    assert [r["key"] for r in sweep] == ["sweep k=1", "sweep k=2", "sweep k=6"]  # comparison keys
    confirm = {r["k"]: r for r in rows if r["group"] == "confirmation"}
    assert set(confirm) == {1, 6} and confirm[1]["successes"] == 6 and confirm[1]["episodes"] == 10
    assert confirm[1]["wilson_low"] < 0.6 < confirm[1]["wilson_high"]


def test_rescue_ratio_with_a_zero_cell_by_hand() -> None:
    """Haldane-Anscombe: +1/2 in every cell; Katz interval on the log scale."""
    ratio, lo, hi = rescue_ratio(5, 12, 0, 12, 0.95)
    a, b, c, d = 5.5, 7.5, 0.5, 12.5
    assert ratio == pytest.approx((a / (a + b)) / (c / (c + d)))
    se = np.sqrt(1 / a - 1 / (a + b) + 1 / c - 1 / (c + d))
    assert (lo, hi) == pytest.approx(
        (ratio * np.exp(-1.959964 * se), ratio * np.exp(1.959964 * se))
    )


def test_enrichment_splits_episodes_by_prior_regret() -> None:
    episodes = _episodes()
    probe = (
        episodes[["seed", "episode"]]
        .drop_duplicates()
        .assign(prior_regret=[0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.0])
    )
    median, quartile = enrichment_rows(episodes, probe, 0.95)
    assert (median["high_n"], median["low_n"]) == (5, 5)
    # rescued = k1 won and k6 lost: episodes 0-4 (the five highest prior regrets)
    assert (median["high_rescued"], median["low_rescued"]) == (5, 0)
    assert median["regret_rescued"] == pytest.approx(0.7)
    assert quartile["high_n"] == 3 and quartile["low_n"] == 3


def test_diagnosis_rows_by_hand() -> None:
    """One row per objective x budget x k: successes with their Wilson interval, and the
    median and minimum final cost."""
    frame = pd.DataFrame(
        {
            "objective": ["simulator"] * 3 + ["official_l2"] * 3,
            "budget": ["masking"] * 6,
            "k": [1] * 6,
            "iterations": [5] * 6,
            "samples": [64] * 6,
            "elites": [8] * 6,
            "success": [True, True, False, False, False, False],
            "final_cost": [0.1, 0.2, 0.9, 1.0, 2.0, 3.0],
        }
    )
    oracle, model = sorted(diagnosis_rows(frame, 0.95), key=lambda r: r["objective"] != "simulator")
    assert (oracle["successes"], oracle["episodes"], model["successes"]) == (2, 3, 0)
    assert oracle["median_final_cost"] == 0.2 and model["min_final_cost"] == 1.0
    lo, hi = sstats.binomtest(2, 3).proportion_ci(0.95, method="wilson")
    assert (oracle["wilson_low"], oracle["wilson_high"]) == pytest.approx((lo, hi))
