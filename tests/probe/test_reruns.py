"""The re-run summary: the largest differences from the locked evaluation, same seed and any."""

from __future__ import annotations

from arcbench.probe.reruns import rerun_summary


def _row(seed: int, same: bool, diff: float, score_diff: float) -> dict:
    return {
        "seed": seed,
        "same_seed_as_locked": same,
        "max_abs_diff": diff,
        "max_abs_score_diff": score_diff,
    }


def test_summary_separates_the_locked_seed_from_the_others() -> None:
    rows = [_row(0, True, 0.0, 0.0), _row(1, False, 0.3, 1.2), _row(0, True, 0.0, 1e-12)]
    summary = rerun_summary(rows)
    assert summary["max_abs_diff_same_seed"] == 0.0
    assert summary["max_abs_score_diff_same_seed"] == 1e-12
    assert summary["max_abs_diff_any_seed"] == 0.3 and summary["reruns"] == rows


def test_summary_without_the_locked_seed_says_none() -> None:
    summary = rerun_summary([_row(1, False, 0.1, 0.2)])
    assert summary["max_abs_diff_same_seed"] is None
    assert summary["max_abs_score_diff_same_seed"] is None
