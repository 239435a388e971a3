"""Table 4's comparisons and controls on hand-built anchors."""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from arcbench.formats import tables
from arcbench.probe.repair import circularity, improvement, method_summary, selection_audit


def _per(regrets: list[float]) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "anchor_id": range(len(regrets)),
            "useful": True,
            "top1_regret": regrets,
            "hit@1": [r == 0 for r in regrets],
            "hit@3": True,
            "rr": 1.0,
            "pairwise_acc": 0.5,
            "spearman": 0.0,
            "ndcg": 1.0,
        }
    )


def test_improvement_is_paired_by_anchor() -> None:
    hard, probe = _per([1.0, 2.0, 3.0, 1.0] * 5), _per([0.0, 1.0, 2.0, 0.0] * 5)
    out = improvement(hard, probe, level=0.95, n_resamples=2000, seed=0)
    assert out["improvement_vs_hard"] == 1.0
    assert out["improvement_ci_low"] == out["improvement_ci_high"] == 1.0  # constant differences
    assert out["permutation_p"] < 0.001 and out["wilcoxon_p"] < 0.001
    assert method_summary(probe)["hit@1"] == 0.5


def test_circularity_controls() -> None:
    costs = pa.table(
        {
            "anchor_id": [0, 0, 0],
            "cand_id": [0, 1, 2],
            "terminal": [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],
            "true_cost": [0.0, 1.0, 2.0],
        }
    )
    terminals = pa.table(
        {"anchor_id": [0, 0, 0], "cand_id": [0, 1, 2], "x": [0.0, 1.0, 4.0], "y": [0.0, 1.0, 0.0]}
    )
    out = circularity(terminals, costs)
    assert np.isclose(out["terminal_error_mean"], 1.0)  # errors 0, 1, 2
    assert np.isclose(out["error_cost_spearman"], 1.0)


def test_selection_audit_reports_a_held_out_best_alternative() -> None:
    costs = tables.to_bytes(
        "costs",
        {"anchor_id": [0, 0], "cand_id": [0, 1], "terminal": [[0.0], [0.0]],
         "true_cost": [0.0, 1.0], "success": [True, False], "useful": [True, True]},
    )  # fmt: skip
    costs_t = pq.read_table(io.BytesIO(costs))
    alternatives = pa.table(
        {"spec": ["a()", "a()", "b()", "b()"], "anchor_id": [0, 0, 0, 0],
         "cand_id": [0, 1, 0, 1], "score": [1.0, 0.0, 0.0, 1.0]},
    )  # fmt: skip
    selection = {
        "env": "wall",
        "selection_sha256": "s",
        "probe": {"family": "a"},
        "hard": {"family": "h"},
        "validation": {
            "probe": [
                {"id": "a()", "spec": {"family": "a"}, "mean_top1_regret": 0.1},
                {"id": "b()", "spec": {"family": "b"}, "mean_top1_regret": 0.2},
            ]
        },
    }
    out = selection_audit(selection, alternatives, costs_t)
    assert out["selected"] == out["retained"] == "a()" and out["held_out_best"] == "b()"
    assert out["held_out_best_alternative_existed"] is True
