"""The rows of the fixed-candidate audit tables (Tables 2 and 5, the maze Mirage rates and the
undertraining control; the encoder-swap tables are in `arcbench.report.swap_rows`), each from the table's entries: the paths
of the score tables it audits and of the pools they are audited on (`workflow/rules/tables.smk`).

Each builder returns the rows (written to CSV as they are) and each table has a `TexSpec` for
its typeset form, so the workflow's scripts are one call each and every row is unit-tested.
"""

from __future__ import annotations

from typing import Any

from arcbench.audit import metrics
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


def undertraining(entries: list[Entry]) -> Rows:
    """The undertraining control: per env x predictor epochs, metrics over useful anchors."""
    rows = []
    for entry in entries:
        scores = tables.read("scores", entry["scores"])
        per = metrics.per_anchor(metrics.joined(scores, tables.read("costs", entry["costs"])))
        rows.append(
            {
                "env": entry["env"],
                "predictor_epochs": entry["epochs"],
                "model_source": scores.schema.metadata[b"model_source"].decode(),
                **metrics.useful_means(per, UNDERTRAINING_MEANS),
            }
        )
    return sorted(rows, key=lambda r: (r["env"], r["predictor_epochs"]))
