"""The CEM-style finite-budget audit on cached scores (the paper's Figure 6).

A sampling planner with budget B only ever ranks B candidates. For each anchor we draw `draws`
random B-subsets of its fixed pool (the same subsets for every scorer, so comparisons are
paired), let each scorer pick its top choice within the subset (lowest score; a tie at the top
counts as the expectation over a uniformly random pick, as in `arcbench.audit.metrics`), and take
the pick's regret against the best candidate of the whole pool: a larger budget can only help a
scorer that ranks well.
"""

from __future__ import annotations

from itertools import combinations
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa

from arcbench.audit import metrics, stats
from arcbench.formats import tables
from arcbench.runtime import rng


def _expected_pick_cost(score: np.ndarray, cost: np.ndarray, subsets: np.ndarray) -> np.ndarray:
    """Per draw (a row of `subsets`, candidate indices), the mean cost of the candidates that tie
    at the subset's lowest score: the expected cost of the pick under a random tie-break."""
    sub = score[subsets]
    top = sub == sub.min(axis=1, keepdims=True)
    return (cost[subsets] * top).sum(axis=1) / top.sum(axis=1)


def anchor_regrets(
    frame: pd.DataFrame, scorers: list[str], sizes: list[int], draws: int, rng: np.random.Generator
) -> pd.DataFrame:
    """Per useful anchor x budget x scorer, the mean regret over the draws. `frame` has one row
    per candidate: anchor_id, cand_id, true_cost, useful and one score column per scorer."""
    rows = []
    for anchor_id, group in frame[frame["useful"]].groupby("anchor_id", sort=True):
        group = group.sort_values("cand_id")
        cost = group["true_cost"].to_numpy()
        n = len(cost)
        for size in sizes:
            b = min(size, n)
            subsets = np.argsort(rng.random((draws, n)), axis=1)[:, :b]
            for scorer in scorers:
                regret = _expected_pick_cost(group[scorer].to_numpy(), cost, subsets) - cost.min()
                rows.append(
                    {
                        "anchor_id": anchor_id,
                        "budget": size,
                        "scorer": scorer,
                        "regret": float(regret.mean()),
                    }
                )
    return pd.DataFrame(rows)


def summary(
    per: pd.DataFrame, level: float, n_resamples: int, seed: int
) -> tuple[list[dict[str, Any]], dict[str, bool]]:
    """Mean regret with its bootstrap CI per budget x scorer, and, for every pair of scorers,
    whether their order is the same at every budget."""
    rows = []
    for (budget, scorer), group in per.groupby(["budget", "scorer"], sort=True):
        values = group["regret"].to_numpy()
        lo, hi = stats.paired_bootstrap_ci(values, level, n_resamples, seed)
        rows.append(
            {
                "budget": int(budget),
                "scorer": scorer,
                "anchors": len(values),
                "mean_regret": float(values.mean()),
                "ci_low": lo,
                "ci_high": hi,
            }
        )
    means = per.groupby(["budget", "scorer"])["regret"].mean().unstack("scorer")
    holds = {
        f"{a} vs {b}": bool(len(set(np.sign(means[a] - means[b]))) == 1)
        for a, b in combinations(sorted(means.columns), 2)
    }
    return rows, holds


def scored_pool(costs: pa.Table, score_tables: dict[str, pa.Table]) -> pd.DataFrame:
    """One row per candidate of the pool: its true cost, useful flag and one score column per
    scorer (the frame `anchor_regrets` reads)."""
    frame = None
    for scorer, scores in score_tables.items():
        joined = metrics.joined(scores, costs).rename(columns={"score": scorer})
        frame = (
            joined
            if frame is None
            else frame.merge(joined[["anchor_id", "cand_id", scorer]], on=["anchor_id", "cand_id"])
        )
    return frame


def budget_rows(entries: list[dict[str, Any]], settings: dict[str, Any]) -> list[dict[str, Any]]:
    """The budget table: per domain x scorer x B, the mean regret with its CI, and whether the
    scorers' order holds at every budget in that domain. Each domain draws its subsets from its
    own stream (seed, "budget", env)."""
    s = settings
    rows = []
    for entry in entries:
        costs = tables.read("costs", entry["costs"])
        frame = scored_pool(
            costs, {k: tables.read("scores", p) for k, p in entry["scores"].items()}
        )
        stream = rng(s["seed"], "budget", entry["env"])
        per = anchor_regrets(frame, list(entry["scores"]), s["sizes"], s["draws"], stream)
        table, holds = summary(per, s["level"], s["resamples"], s["seed"])
        every = all(holds.values())
        rows += [
            {"env": entry["env"], **row, "order_holds_at_every_budget": every} for row in table
        ]
        print(entry["env"], holds)
    return rows
