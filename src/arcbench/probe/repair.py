"""Table 4's evidence from the probe's test-split scores: per method the rank metrics, the
probe's regret improvement over the hard baseline with its uncertainty, the circularity controls,
and the selection audit (was a held-out-best alternative passed over?).

Every comparison is paired by anchor over the useful anchors of the pool.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
from scipy import stats as sstats

from arcbench.audit import metrics, stats
from arcbench.formats import tables

RANK_METRICS = {k: v for k, v in metrics.RANK_MEANS.items() if k != "wrong_rate"}


def method_summary(per: pd.DataFrame) -> dict[str, Any]:
    """Means of the rank metrics over the useful anchors."""
    return metrics.useful_means(per, RANK_METRICS)


def improvement(
    baseline: pd.DataFrame, method: pd.DataFrame, level: float, n_resamples: int, seed: int
) -> dict[str, float]:
    """Paired over useful anchors: the bootstrap CI of mean(baseline regret - method regret),
    the sign-flip permutation p and the Wilcoxon signed-rank p."""
    a = baseline[baseline["useful"]].set_index("anchor_id")["top1_regret"]
    b = method[method["useful"]].set_index("anchor_id")["top1_regret"].reindex(a.index)
    diffs = (a - b).to_numpy()
    lo, hi = stats.paired_bootstrap_ci(diffs, level, n_resamples, seed)
    nonzero = np.any(diffs != 0)
    return {
        "improvement_vs_hard": float(diffs.mean()),
        "improvement_ci_low": lo,
        "improvement_ci_high": hi,
        "permutation_p": stats.permutation_test(a.to_numpy(), b.to_numpy(), n_resamples, seed),
        "wilcoxon_p": stats.wilcoxon(a.to_numpy(), b.to_numpy()) if nonzero else 1.0,
    }


def circularity(terminals: pa.Table, costs: pa.Table) -> dict[str, float]:
    """Mean distance between predicted and executed terminals, and Spearman(prediction error,
    true cost) over candidates: a probe that recovered oracle terminals, or was accurate only near
    the answer, would show a small error or a strong negative correlation."""
    pred = np.stack([terminals.column("x").to_numpy(), terminals.column("y").to_numpy()], axis=1)
    if terminals.column("cand_id").to_pylist() != costs.column("cand_id").to_pylist():
        raise ValueError("predicted terminals and costs are not in the same row order")
    error = np.linalg.norm(pred - tables.list_column(costs, "terminal")[:, :2], axis=1)
    rho = sstats.spearmanr(error, costs.column("true_cost").to_numpy()).statistic
    return {"terminal_error_mean": float(error.mean()), "error_cost_spearman": float(rho)}


def selection_audit(
    selection: dict[str, Any], alternatives: pa.Table, costs: pa.Table
) -> dict[str, Any]:
    """The validation-selected probe next to every grid alternative's held-out regret, and
    whether some alternative did better on test (it is reported, never adopted)."""
    frame = alternatives.to_pandas()
    rows = []
    for spec, group in frame.groupby("spec", sort=True):
        scores = pa.Table.from_pandas(
            group[["anchor_id", "cand_id", "score"]], preserve_index=False
        )
        per = metrics.per_anchor(metrics.joined(scores, costs))
        regret = metrics.useful_means(per, {"mean_top1_regret": "top1_regret"})
        rows.append({"spec": spec, "test_mean_top1_regret": regret["mean_top1_regret"]})
    best = min(rows, key=lambda r: (r["test_mean_top1_regret"], r["spec"]))
    validation = {r["id"]: r["mean_top1_regret"] for r in selection["validation"]["probe"]}
    selected = next(
        r["id"] for r in selection["validation"]["probe"] if r["spec"] == selection["probe"]
    )
    for row in rows:
        row["val_mean_top1_regret"] = validation[row["spec"]]
    return {
        "env": selection["env"],
        "selection_sha256": selection["selection_sha256"],
        "selected": selected,
        "selected_on": "val",
        "hard_baseline": selection["hard"],
        "alternatives": rows,
        "held_out_best": best["spec"],
        "held_out_best_alternative_existed": best["spec"] != selected
        and best["test_mean_top1_regret"]
        < next(r["test_mean_top1_regret"] for r in rows if r["spec"] == selected),
        "retained": selected,
    }
