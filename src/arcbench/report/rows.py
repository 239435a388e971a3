"""The rows of the fixed-candidate audit tables (Tables 2 and 5, the maze Mirage rates and the
undertraining control; the encoder-swap tables are in `arcbench.report.swap_rows`), each from the table's entries: the paths
of the score tables it audits and of the pools they are audited on (`workflow/rules/tables.smk`).

Each builder returns the rows (written to CSV as they are) and each table has a `TexSpec` for
its typeset form, so the workflow's scripts are one call each and every row is unit-tested.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from arcbench.audit import cost_sensitivity, metrics, stats
from arcbench.audit.summaries import interval_cell, model_label, regret_cell, summarise_entry
from arcbench.formats import tables
from arcbench.report.writers import TexSpec

Entry = dict[str, Any]
Rows = list[dict[str, Any]]
REGRET_HEADER = "Mean top-1 regret [95\\% CI]"


def regret_cells(row: dict[str, Any]) -> dict[str, Any]:
    """The TeX's `mean [lo, hi]` regret cell of a summary row."""
    return {"regret": regret_cell(row)}


def official_audits(entries: list[Entry], settings: dict[str, Any]) -> Rows:
    """Table 2: per env, the audited model + scorer and its rankability summary."""
    rows = []
    for entry in entries:
        scores, row = summarise_entry(entry, settings)
        rows.append({"env": entry["env"], "model": model_label(scores), **row})
    return rows


OFFICIAL_AUDITS = TexSpec(
    [
        ("env", "Environment"),
        ("model", "Model + scorer"),
        ("anchors", "Anchors"),
        ("useful", "Useful"),
        ("seeds_positive", "Seeds pos."),
        ("regret", REGRET_HEADER),
        ("wrong_rate", "Wrong rate"),
        ("hit@1", "Hit@1"),
    ],
    "Generated-candidate scoring audits of the latent planning objective (model source named "
    "in each row).",
    regret_cells,
)


def maze_mirage(entries: list[Entry], settings: dict[str, Any]) -> Rows:
    """Strong-Mirage anchors of the maze domains (PointMaze, Wall) under the audited model."""
    rows = []
    for entry in entries:
        scores, row = summarise_entry(entry, settings)
        keep = ("anchors", "useful", "strong_mirage_anchors", "strong_mirage_rate")
        rows.append({"env": entry["env"], "model": model_label(scores)} | {k: row[k] for k in keep})
    return rows


MAZE_MIRAGE = TexSpec(
    [
        ("env", "Environment"),
        ("model", "Model + scorer"),
        ("mirage", "Strong-Mirage anchors"),
        ("pct", "\\%"),
    ],
    "Strong-Mirage anchors (n/useful) on the held-out maze pools.",
    lambda row: {
        "mirage": f"{row['strong_mirage_anchors']}/{row['useful']}",
        "pct": f"{100 * row['strong_mirage_rate']:.1f}",
    },
)


def topology_stress(entries: list[Entry], settings: dict[str, Any]) -> Rows:
    """Table 5: terminal-distance scorers against the breadth-first true cost, per layout and
    anchor protocol (`env` is the entry's layout: the wall-straddling pools are envs of their
    own, `arcbench.envs.registry.topology_protocol`). `key` (protocol and scorer) is what the
    paper comparison matches."""
    rows = []
    for entry in entries:
        scores, row = summarise_entry(entry, settings)
        klass = scores.schema.metadata[b"scorer_class"].decode()
        protocol, scorer = entry["protocol"], entry["scorer"]
        rows.append(
            {
                "env": entry["layout"],
                "protocol": protocol,
                "scorer": scorer,
                "key": f"{protocol} {scorer}",
                "scorer_class": klass,
                **row,
            }
        )
    return rows


TOPOLOGY_STRESS = TexSpec(
    [
        ("env", "Environment"),
        ("protocol", "Anchors drawn"),
        ("scorer", "Scorer"),
        ("anchors", "Anchors"),
        ("regret", REGRET_HEADER),
        ("wrong_rate", "Wrong rate"),
        ("hit@1", "Hit@1"),
        ("spearman", "Spearman"),
    ],
    "Topology-stress diagnosis (diagnostic scorers read executed terminals by design; "
    "no training, no selection). Uniform anchors: start and goal anywhere; wall-straddling: "
    "the straight segment crosses a wall, the way around is longer and leads away from the "
    "goal for the whole candidate horizon, which is shorter than the geodesic.",
    regret_cells,
)

UNDERTRAINING_MEANS = {
    k: metrics.RANK_MEANS[k] for k in ("mean_top1_regret", "wrong_rate", "hit@1", "hit@3")
}
# per-anchor column -> table key prefix of its paired difference to another budget
UNDERTRAINING_DIFFS = {"top1_regret": "regret", "wrong": "wrong"}


def _paired(
    per: pd.DataFrame, other: pd.DataFrame, settings: dict[str, Any]
) -> dict[str, tuple[float, float, float]]:
    """Per table key: the mean paired difference (this budget - `other`) of its per-anchor
    column over the useful anchors, and its bootstrap CI at the audits' level and resamples."""
    pair = per.merge(other, on="anchor_id", suffixes=("", "_other"), validate="one_to_one")
    pair = pair[pair["useful"]]
    out = {}
    for column, key in UNDERTRAINING_DIFFS.items():
        diffs = (pair[column] - pair[f"{column}_other"]).to_numpy()
        lo, hi = stats.paired_bootstrap_ci(
            diffs, settings["level"], settings["resamples"], settings["seed"]
        )
        out[key] = (float(diffs.mean()), lo, hi)
    return out


def _improves(paired: dict[str, tuple[float, float, float]]) -> bool:
    """A larger budget is better on these anchors: the CI of (this - larger) (`_paired`) lies
    above 0 for the top-1 regret or the wrong rate."""
    return any(lo > 0 for _, lo, _ in paired.values())


def _against_largest(paired: dict[str, tuple[float, float, float]]) -> dict[str, float]:
    cells = {}
    for key, (mean, lo, hi) in paired.items():
        cells |= {f"{key}_minus_largest": mean, f"{key}_ci_low": lo, f"{key}_ci_high": hi}
    return cells


def _heldout_losses(path: str) -> dict[int, np.ndarray]:
    """Predictor epochs -> its loss on each development trajectory, in trajectory order."""
    frame = tables.read("heldout_losses", path).to_pandas()
    return {
        int(epochs): group.sort_values("trajectory")["loss"].to_numpy()
        for epochs, group in frame.groupby("predictor_epochs")
    }


def undertraining(entries: list[Entry], settings: dict[str, Any]) -> Rows:
    """The undertraining control: per env x predictor epochs, metrics over useful anchors, the
    paired difference to the same env's largest budget, and `better_budgets`: the larger
    budgets that beat this one (`_improves`). A budget is `undertrained` when any does, so
    "the numbers stopped moving" is computed, not read off two means: a larger budget that is
    worse (overfitting) or indistinguishable does not count against it. `shipped` marks the
    budget the audits use (model `local`). Beside them, each budget's held-out loss on the
    env's development data (`heldout_loss`, the evidence the schedule was chosen on) and its
    paired difference to the largest budget's, trajectory by trajectory; it does not enter
    `undertrained`, which is decided on the candidates."""
    per: dict[str, list[tuple[Entry, Any, pd.DataFrame]]] = {}
    for entry in sorted(entries, key=lambda e: (e["env"], e["epochs"])):
        scores = tables.read("scores", entry["scores"])
        anchors = metrics.per_anchor(metrics.joined(scores, tables.read("costs", entry["costs"])))
        per.setdefault(entry["env"], []).append((entry, scores, anchors))
    rows = []
    for budgets in per.values():
        heldout = _heldout_losses(budgets[0][0]["heldout"])
        largest_loss = heldout[budgets[-1][0]["epochs"]]
        for i, (entry, scores, anchors) in enumerate(budgets):
            larger = budgets[i + 1 :]  # each pair's bootstrap once; the last is the largest
            paired = [_paired(anchors, a, settings) for _, _, a in larger]
            largest = paired[-1] if paired else _paired(anchors, anchors, settings)
            better = [
                e["epochs"] for (e, _, _), p in zip(larger, paired, strict=True) if _improves(p)
            ]
            loss = heldout[entry["epochs"]]
            diffs = loss - largest_loss
            lo, hi = stats.paired_bootstrap_ci(
                diffs, settings["level"], settings["resamples"], settings["seed"]
            )
            rows.append(
                {
                    "env": entry["env"],
                    "predictor_epochs": entry["epochs"],
                    "shipped": entry["model"] == "local",
                    "model_source": scores.schema.metadata[b"model_source"].decode(),
                    **metrics.useful_means(anchors, UNDERTRAINING_MEANS),
                    **_against_largest(largest),
                    "heldout_loss": float(loss.mean()),
                    "heldout_minus_largest": float(diffs.mean()),
                    "heldout_ci_low": lo,
                    "heldout_ci_high": hi,
                    "better_budgets": " ".join(map(str, better)),
                    "undertrained": bool(better),
                }
            )
    return rows


def cost_definition_sensitivity(entries: list[Entry], settings: dict[str, Any]) -> Rows:
    """Table 2's columns under this project's true cost and under the official evaluation's
    (`arcbench.audit.cost_definitions`), per env, on the project's useful anchors."""
    rows = []
    for entry in entries:
        scores = tables.read("scores", entry["scores"])
        official = tables.read("official_costs", entry["official_costs"])
        for row in cost_sensitivity.sensitivity(
            scores, tables.read("costs", entry["costs"]), official, settings
        ):
            rows.append({"env": entry["env"], "model": model_label(scores), **row})
    return rows


def _interval(row: dict[str, Any], key: str) -> str:
    """`mean [lo, hi]` of one definition's (or the difference's) columns; a dash where the
    difference is not defined (regret is in each cost's own units)."""
    if pd.isna(row[key]):
        return "--"
    return interval_cell(row[key], row[f"{key}_ci_low"], row[f"{key}_ci_high"])


COST_DEFINITION_SENSITIVITY = TexSpec(
    [
        ("env", "Environment"),
        ("metric", "Metric"),
        ("useful", "Useful (ours)"),
        ("useful_official", "Useful (official)"),
        ("best_changed", "Best changes"),
        ("ours_cell", "Ours [95\\% CI]"),
        ("official_cell", "Official [95\\% CI]"),
        ("diff_cell", "Official $-$ ours [95\\% CI]"),
    ],
    "Sensitivity of the fixed-candidate audit to the true-cost definition: this project's "
    "(task coordinates in comparable units) against the official evaluation's state distance "
    "(raw state L2; MetaWorld: tcp to target), on the same executed terminals and the project's "
    "useful anchors. Best changes: the fraction of those anchors whose best candidates under the "
    "two definitions share none.",
    lambda row: {
        "ours_cell": _interval(row, "ours"),
        "official_cell": _interval(row, "official"),
        "diff_cell": _interval(row, "diff"),
    },
)
