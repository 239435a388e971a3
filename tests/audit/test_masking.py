"""Table 6's statistics against a hand computation: paired counts, McNemar, the bootstrap."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sstats

from arcbench.audit.masking import (
    diagnosis_rows,
    enrichment_rows,
    floor_replan_rows,
    floor_row,
    masking_row,
    replan_rows,
    rescue_ratio,
    uncorrected_ratio,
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
    median, quartile, *_ = enrichment_rows(episodes, probe, 0.95)
    assert (median["population"], median["role"]) == ("pooled", "primary")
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


def test_the_enrichment_sensitivity_rows_by_hand() -> None:
    """The rows fixed in advance beside the primary ones: split by a wrong first-plan top-1
    (prior regret > 0) over the pooled pairs and over the sweep seed, the sweep seed's median
    split, and the uncorrected ratio beside the Haldane-Anscombe one on every row."""
    episodes = _episodes()  # seed 0: episodes 0-4 (rescued: all five), seed 1: 5-9 (none)
    regret = [0.9, 0.0, 0.7, 0.0, 0.5, 0.4, 0.0, 0.2, 0.0, 0.0]
    probe = episodes[["seed", "episode"]].drop_duplicates().assign(prior_regret=regret)
    rows = {(r["split"], r["population"]): r for r in enrichment_rows(episodes, probe, 0.95)}
    assert set(rows) == {
        ("median", "pooled"), ("quartile", "pooled"), ("top1_wrong", "pooled"),
        ("median", "sweep seed"), ("top1_wrong", "sweep seed"),
    }  # fmt: skip
    wrong = rows[("top1_wrong", "pooled")]
    assert wrong["role"] == "sensitivity"
    # regret > 0: episodes 0, 2, 4 (rescued) and 5, 7 (not); regret 0: 1, 3 (rescued), 6, 8, 9
    assert (wrong["high_n"], wrong["high_rescued"], wrong["low_n"], wrong["low_rescued"]) == (
        5, 3, 5, 2,
    )  # fmt: skip
    assert wrong["ratio_uncorrected"] == pytest.approx((3 / 5) / (2 / 5))
    assert wrong["ratio"] == pytest.approx((3.5 / 6) / (2.5 / 6))
    sweep = rows[("top1_wrong", "sweep seed")]
    assert (sweep["episodes"], sweep["high_n"], sweep["low_n"]) == (5, 3, 2)
    # every sweep episode is rescued: both groups at rate 1
    assert sweep["ratio_uncorrected"] == pytest.approx(1.0)
    sweep_median = rows[("median", "sweep seed")]  # median 0.5: high = 0.9, 0.7
    assert (sweep_median["high_n"], sweep_median["low_n"]) == (2, 3)


def test_the_enrichment_under_the_official_cost_reads_its_own_probe() -> None:
    """(e): the same splits over the pooled pairs, the prior regret from the probe under the
    official evaluation's cost; the rows under ours are unchanged by it."""
    episodes = _episodes()
    keys = episodes[["seed", "episode"]].drop_duplicates()
    ours = keys.assign(prior_regret=[0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.0])
    official = keys.assign(prior_regret=[0.0] * 5 + [1.0] * 5)  # the reverse order
    without = enrichment_rows(episodes, ours, 0.95)
    rows = enrichment_rows(episodes, ours, 0.95, official)
    assert pd.DataFrame(rows[: len(without)]).equals(pd.DataFrame(without))  # NaN-aware
    assert {r["cost"] for r in without} == {"ours"}
    median, wrong = rows[len(without) :]
    assert (median["cost"], median["split"], median["role"]) == (
        "official",
        "median",
        "sensitivity",
    )
    # high official regret: episodes 5-9 (none rescued); low: 0-4 (all five rescued)
    assert (median["high_rescued"], median["low_rescued"]) == (0, 5)
    assert median["ratio_uncorrected"] == 0.0
    assert (wrong["high_n"], wrong["low_n"]) == (5, 5)


def test_the_uncorrected_ratio_when_a_group_has_no_rescue() -> None:
    assert uncorrected_ratio(4, 8, 0, 8) == float("inf")  # only the low group has none
    assert uncorrected_ratio(0, 8, 2, 8) == 0.0
    assert np.isnan(uncorrected_ratio(0, 8, 0, 8))  # neither: undefined
    assert np.isnan(uncorrected_ratio(1, 0, 1, 8))  # an empty group
    ratio, lo, hi = rescue_ratio(4, 8, 0, 8, 0.95)  # the corrected one stays finite
    assert np.isfinite([ratio, lo, hi]).all() and ratio == pytest.approx((4.5 / 9) / (0.5 / 9))


def _floor_episodes() -> pd.DataFrame:
    return pd.DataFrame(
        {"seed": [0, 0, 1, 1], "episode": [0, 1, 0, 1], "k": [0] * 4,
         "success": [True, False, False, False], "final_cost": [0.1, 1.0, 2.0, 3.0],
         "planner_queries": [0] * 4}
    )  # fmt: skip


def test_a_floor_row_is_the_same_at_every_k() -> None:
    row = floor_row(_floor_episodes())
    assert (row["pairs"], row["seeds"], row["k1_success"], row["k6_success"]) == (4, 2, 1, 1)
    assert row["delta_pp"] == 0.0 and row["mcnemar_p"] == 1.0
    assert (row["discordant_k1_only"], row["discordant_k6_only"]) == (0, 0)
    assert np.isnan(row["query_ratio"])  # no planner, no query
    (line,) = floor_replan_rows(_floor_episodes(), 0.95)
    assert (line["group"], line["k"], line["episodes"], line["successes"]) == ("floor", 0, 4, 1)
    assert line["mean_final_cost"] == pytest.approx(1.525)
