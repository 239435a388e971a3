"""The rows of the fixed-candidate audit tables (Tables 2 and 5, the maze Mirage rates and the
undertraining control; the encoder-swap tables are in `arcbench.report.swap_rows`), each from the table's entries: the paths
of the score tables it audits and of the pools they are audited on (`workflow/rules/tables.smk`).

Each builder returns the rows (written to CSV as they are) and each table has a `TexSpec` for
its typeset form, so the workflow's scripts are one call each and every row is unit-tested.
"""

from __future__ import annotations

from typing import Any

import pandas as pd

from arcbench.audit import metrics, stats
from arcbench.audit.summaries import model_label, regret_cell, summarise_entry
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
# per-anchor column -> table key prefix of its paired difference to the env's largest budget
UNDERTRAINING_DIFFS = {"top1_regret": "regret", "wrong": "wrong"}


def _against_largest(
    per: pd.DataFrame, largest: pd.DataFrame, settings: dict[str, Any]
) -> dict[str, Any]:
    """Paired differences (this budget - the largest) of the per-anchor top-1 regret and wrong
    flag over the useful anchors, each with its bootstrap CI. "The numbers stopped moving" is
    then a computed statement, not a reading of two means: a budget whose CIs both contain 0 is
    indistinguishable from the largest on these anchors."""
    pair = per.merge(largest, on="anchor_id", suffixes=("", "_largest"), validate="one_to_one")
    pair = pair[pair["useful"]]
    row: dict[str, Any] = {}
    for column, key in UNDERTRAINING_DIFFS.items():
        diffs = (pair[column] - pair[f"{column}_largest"]).to_numpy()
        lo, hi = stats.paired_bootstrap_ci(
            diffs, settings["level"], settings["resamples"], settings["seed"]
        )
        row[f"{key}_minus_largest"] = float(diffs.mean())
        row[f"{key}_ci_low"], row[f"{key}_ci_high"] = lo, hi
    row["differs_from_largest"] = any(
        row[f"{key}_ci_low"] > 0 or row[f"{key}_ci_high"] < 0
        for key in UNDERTRAINING_DIFFS.values()
    )
    return row


def undertraining(entries: list[Entry], settings: dict[str, Any]) -> Rows:
    """The undertraining control: per env x predictor epochs, metrics over useful anchors and
    the paired difference to the same env's largest budget (`_against_largest`); `shipped`
    marks the budget the audits use (model `local`)."""
    per = []
    for entry in entries:
        scores = tables.read("scores", entry["scores"])
        anchors = metrics.per_anchor(metrics.joined(scores, tables.read("costs", entry["costs"])))
        per.append((entry, scores, anchors))
    by_budget = sorted(per, key=lambda item: item[0]["epochs"])
    largest = {entry["env"]: anchors for entry, _, anchors in by_budget}  # the last one wins
    rows = []
    for entry, scores, anchors in per:
        rows.append(
            {
                "env": entry["env"],
                "predictor_epochs": entry["epochs"],
                "shipped": entry["model"] == "local",
                "model_source": scores.schema.metadata[b"model_source"].decode(),
                **metrics.useful_means(anchors, UNDERTRAINING_MEANS),
                **_against_largest(anchors, largest[entry["env"]], settings),
            }
        )
    return sorted(rows, key=lambda r: (r["env"], r["predictor_epochs"]))
