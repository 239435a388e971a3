"""Which channel plans: the closed loop's runs of one env compared pairwise on paired episodes.

A closed-loop success says a model plans, not with what. The runs of an env differ in one
channel each: `lewm` with the official objective (latent plus alpha times proprio) and with the
latent alone (`visual_l2`), the proprio-only control (no image input, `proprio_l2`), the
stand-in, and the floors (no model). All run the same episodes (seed, episode: same start, goal
and, for the planners, the same noise), so two runs are compared by the exact McNemar test on
their discordant episodes at k = 1 (a floor, which never replans, with its only episode). A
pair's verdict is the run with more successes where p < `alpha`, else a tie: the table says
which channel carries the planning, and whether anything beats doing nothing.
"""

from __future__ import annotations

from itertools import combinations
from typing import Any

import pandas as pd

from arcbench.audit import stats


def _outcomes(frame: pd.DataFrame, k: int) -> pd.Series:
    """Success per (seed, episode) at replan interval k; a floor's (k = 0) whatever k."""
    ks = set(frame["k"])
    runs = frame[frame["k"] == (k if k in ks else min(ks))]
    return runs.set_index(["seed", "episode"])["success"].astype(bool)


def attribution_rows(
    env: str, runs: list[tuple[str, pd.DataFrame]], level: float, alpha: float = 0.05, k: int = 1
) -> list[dict[str, Any]]:
    """Every pair (a, b) of one env's runs (`(name, episodes)` in table order) on the episodes
    both ran: each one's successes and Wilson interval, the discordant counts, the McNemar p and
    the verdict."""
    outcomes = [(name, _outcomes(frame, k)) for name, frame in runs]
    rows = []
    for (a, sa), (b, sb) in combinations(outcomes, 2):
        both = pd.concat([sa.rename("a"), sb.rename("b")], axis=1, join="inner")
        if both.empty:
            raise ValueError(f"{env}: runs '{a}' and '{b}' share no episode")
        x, y = both["a"].to_numpy(bool), both["b"].to_numpy(bool)
        n, only_a, only_b = len(both), int((x & ~y).sum()), int((~x & y).sum())
        p = stats.mcnemar_exact(only_a, only_b)
        verdict = "tie"
        if p < alpha and only_a != only_b:
            verdict = a if only_a > only_b else b
        a_lo, a_hi = stats.wilson_interval(int(x.sum()), n, level)
        b_lo, b_hi = stats.wilson_interval(int(y.sum()), n, level)
        rows.append(
            {
                "env": env,
                "a": a,
                "b": b,
                "k": k,
                "episodes": n,
                "a_successes": int(x.sum()),
                "a_rate": float(x.mean()),
                "a_wilson_low": a_lo,
                "a_wilson_high": a_hi,
                "b_successes": int(y.sum()),
                "b_rate": float(y.mean()),
                "b_wilson_low": b_lo,
                "b_wilson_high": b_hi,
                "a_only": only_a,
                "b_only": only_b,
                "mcnemar_p": p,
                "better": verdict,
            }
        )
    return rows
