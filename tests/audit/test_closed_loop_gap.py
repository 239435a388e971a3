"""The closed-loop gap's statistics on hand-built episodes: pairing with raw CEM, McNemar on the
discordant pairs, Wilson intervals, and the online agreement pooled over CEM iterations."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from arcbench.audit import stats
from arcbench.audit.closed_loop_gap import gap_rows


def _frame(weight: float, success: list[bool], rho: list[list[float]], agree: list[list[int]]):
    n = len(success)
    return pd.DataFrame({"seed": [100] * n, "episode": range(n), "weight": weight,
                         "success": success, "final_cost": [0.5] * n, "spearman": rho,
                         "planner_queries": [16 * len(r) for r in rho],
                         "argmin_agree": agree})  # fmt: skip


def test_each_planner_is_paired_with_raw_cem_on_its_own_episodes() -> None:
    raw = _frame(0.0, [True, True, False, True], [[0.1, 0.3]] * 4, [[1, 0]] * 4)
    probe = _frame(1.0, [False, True, True], [[float("nan"), -0.2], [0.0, 0.1], [0.4, 0.5]],
                   [[0, 0], [1, 0], [0, 0]])  # fmt: skip
    rows = gap_rows({"probe": probe, "raw": raw}, level=0.95)
    assert [r["method"] for r in rows] == ["raw", "probe"]
    first, second = rows
    assert (first["episodes"], first["successes"]) == (4, 3)
    assert all(math.isnan(first[k]) for k in ("raw_successes", "mcnemar_p"))
    # probe vs raw on raw's first three episodes: raw 2/3, probe 2/3, one discordant each way
    assert (second["raw_successes"], second["successes"]) == (2, 2)
    assert (second["discordant_planner_only"], second["discordant_raw_only"]) == (1, 1)
    assert second["mcnemar_p"] == stats.mcnemar_exact(1, 1)
    assert (second["wilson_low"], second["wilson_high"]) == stats.wilson_interval(2, 3, 0.95)
    # six iterations, one without a correlation (a constant set): counted, not averaged
    assert second["iterations"] == 6 and second["spearman_undefined"] == 1
    assert second["spearman_mean"] == pytest.approx((-0.2 + 0.0 + 0.1 + 0.4 + 0.5) / 5)
    assert second["argmin_agreement_pct"] == pytest.approx(100 / 6)
    assert second["argmin_chance_pct"] == pytest.approx(100 / 16)  # 16 samples a set


def test_a_planner_episode_without_a_raw_partner_is_refused() -> None:
    raw = _frame(0.0, [True], [[0.1]], [[1]])
    mix = _frame(0.5, [True, False], [[0.1], [0.2]], [[1], [0]])
    with pytest.raises(ValueError, match="1 episodes have no raw-CEM partner"):
        gap_rows({"raw": raw, "mix50": mix}, level=0.95)
    with pytest.raises(ValueError, match="no 'raw' planner"):
        gap_rows({"mix50": mix}, level=0.95)
