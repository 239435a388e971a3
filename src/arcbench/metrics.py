"""Per-anchor rankability metrics of a scorer against executed true costs.

Conventions (explicit, because ties are common: zero actions, identical expert replays):
- lower score = preferred; the top-1 pick is the lowest score, ties broken by the lowest cand_id;
- the best candidates are all those attaining the minimum true cost (a tie is a shared best);
- top-1 regret = cost(top-1) - min cost; an anchor is "wrong" when that regret is > 0;
- Hit@k: some best candidate is among the k lowest scores (same tie-break).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pyarrow as pa


def joined(scores: pa.Table, costs: pa.Table) -> pd.DataFrame:
    """Scores and costs on (anchor_id, cand_id); every candidate must have both."""
    left = scores.select(["anchor_id", "cand_id", "score"]).to_pandas()
    right = costs.select(["anchor_id", "cand_id", "true_cost", "useful"]).to_pandas()
    frame = left.merge(right, on=["anchor_id", "cand_id"], how="outer", indicator=True)
    if (frame["_merge"] != "both").any():
        bad = (
            frame.loc[frame["_merge"] != "both", ["anchor_id", "cand_id"]]
            .head(3)
            .to_dict("records")
        )
        raise ValueError(f"scores and costs cover different candidates, e.g. {bad}")
    return frame.drop(columns="_merge").sort_values(["anchor_id", "cand_id"], kind="stable")


def per_anchor(frame: pd.DataFrame, ks: tuple[int, ...] = (1, 3)) -> pd.DataFrame:
    """One row per anchor: useful, top1_regret, wrong, hit@k."""
    rows = []
    for anchor_id, group in frame.groupby("anchor_id", sort=True):
        order = np.lexsort((group["cand_id"].to_numpy(), group["score"].to_numpy()))
        cost = group["true_cost"].to_numpy()[order]
        best = cost.min()
        regret = float(cost[0] - best)
        row = {
            "anchor_id": anchor_id,
            "useful": bool(group["useful"].iloc[0]),
            "top1_regret": regret,
            "wrong": regret > 0,
        }
        for k in ks:
            row[f"hit@{k}"] = bool((cost[:k] == best).any())
        rows.append(row)
    return pd.DataFrame(rows)
