"""Which channel plans: pairwise McNemar comparisons of an env's runs, by hand."""

from __future__ import annotations

import pandas as pd
import pytest
from scipy import stats as sstats

from arcbench.audit.attribution import attribution_rows


def _runs(successes: list[int], k: int = 1) -> pd.DataFrame:
    n = len(successes)
    return pd.DataFrame(
        {"seed": [i // 5 for i in range(n)], "episode": [i % 5 for i in range(n)], "k": [k] * n,
         "success": [bool(s) for s in successes]}
    )  # fmt: skip


def test_pairs_by_hand() -> None:
    official = _runs([1] * 9 + [0])
    visual = _runs([1] * 8 + [0, 0])
    proprio = _runs([0] * 10)
    floor = _runs([0] * 9 + [1], k=0)  # a floor: k = 0, paired with every k=1 episode
    named = [("lewm (official)", official), ("lewm (visual)", visual), ("proprio", proprio),
             ("floor", floor)]  # fmt: skip
    rows = {(r["a"], r["b"]): r for r in attribution_rows("pointmaze", named, 0.95)}
    assert len(rows) == 6  # every unordered pair once, in table order
    tie = rows[("lewm (official)", "lewm (visual)")]
    assert (tie["a_only"], tie["b_only"], tie["better"]) == (1, 0, "tie")
    assert tie["mcnemar_p"] == pytest.approx(1.0)
    win = rows[("lewm (official)", "proprio")]
    assert (win["a_successes"], win["b_successes"], win["a_only"], win["b_only"]) == (9, 0, 9, 0)
    assert win["mcnemar_p"] == pytest.approx(2 * 0.5**9) and win["better"] == "lewm (official)"
    lo, hi = sstats.binomtest(9, 10).proportion_ci(0.95, method="wilson")
    assert (win["a_wilson_low"], win["a_wilson_high"]) == pytest.approx((lo, hi))
    against_floor = rows[("lewm (official)", "floor")]
    assert (against_floor["a_only"], against_floor["b_only"]) == (9, 1)
    assert against_floor["episodes"] == 10 and against_floor["k"] == 1


def test_runs_without_a_shared_episode_are_refused() -> None:
    other = _runs([1, 0]).assign(seed=7)
    with pytest.raises(ValueError, match="share no episode"):
        attribution_rows("wall", [("a", _runs([1, 0])), ("b", other)], 0.95)
