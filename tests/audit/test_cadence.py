"""The cadence audit's row: per-seed rates, the exact seed-level bootstrap, the degenerate rule."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from arcbench.audit import stats
from arcbench.audit.cadence import cadence_row, degenerate


def _frame(k1: list[list[bool]], k6: list[list[bool]]) -> pd.DataFrame:
    rows = [
        {"seed": s, "episode": e, "k": k, "success": ok}
        for k, seeds in ((1, k1), (6, k6))
        for s, outcomes in enumerate(seeds)
        for e, ok in enumerate(outcomes)
    ]
    return pd.DataFrame(rows)


def test_the_paper_degenerate_rows_come_out_degenerate_at_a_10_percent_floor() -> None:
    assert degenerate(4 / 60, 0 / 60, 0.10)  # MetaWorld V-JEPA 1 ViT-L
    assert degenerate(3 / 60, 2 / 60, 0.10)  # MetaWorld V-JEPA 2 ViT-L
    assert not degenerate(26 / 60, 14 / 60, 0.10)  # V-JEPA 2 ViT-G: 1.86x
    assert not degenerate(66 / 120, 27 / 120, 0.10)  # Push-T DINOv2: 2.44x


def test_cadence_row_by_hand() -> None:
    k1 = [[True, True], [True, False], [False, False]]
    k6 = [[True, False], [False, False], [False, False]]
    row = cadence_row(_frame(k1, k6), 0.95, floor=0.10)
    assert (row["seeds"], row["k1_success"], row["k1_episodes"], row["k6_success"]) == (3, 3, 6, 1)
    assert row["k1_rate"] == pytest.approx(0.5) and row["k6_rate"] == pytest.approx(1 / 6)
    _, lo, hi = stats.seed_bootstrap_interval(np.array([1.0, 0.5, 0.0]), 0.95)
    assert (row["k1_ci_low"], row["k1_ci_high"]) == (lo, hi)
    assert not row["degenerate"] and row["ratio"] == pytest.approx(3.0)


def test_a_zero_k6_success_gives_no_ratio() -> None:
    row = cadence_row(_frame([[True, False]] * 2, [[False, False]] * 2), 0.95, floor=0.10)
    assert row["degenerate"] and math.isnan(row["ratio"])
