"""The rows of the fixed-candidate audit tables (Tables 2, 3 and 5, the maze Mirage rates, the
family decomposition and the undertraining control), each from the table's entries: the paths
of the score tables it audits and of the pools they are audited on (`workflow/rules/tables.smk`).

Each builder returns the rows (written to CSV as they are) and each table has a `TexSpec` for
its typeset form, so the workflow's scripts are one call each and every row is unit-tested.
"""

from __future__ import annotations

from typing import Any

from arcbench.audit import metrics
from arcbench.audit.decomposition import dominant, family_rows, top_pick_families
from arcbench.audit.summaries import (
    anchor_metrics,
    model_label,
    regret_cell,
    summarise_anchors,
    summarise_entry,
)
from arcbench.formats import tables
from arcbench.report.writers import TexSpec

Entry = dict[str, Any]
Rows = list[dict[str, Any]]
REGRET_HEADER = "Mean top-1 regret [95\\% CI]"


def _regret(row: dict[str, Any]) -> dict[str, Any]:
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
    _regret,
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


def encoder_swap(entries: list[Entry], settings: dict[str, Any]) -> Rows:
    """Table 3: per env x frozen backbone (predictor, objective, candidates and budget fixed),
    the rankability summary and the dominant top-pick family."""
    rows = []
    for entry in entries:
        scores = tables.read("scores", entry["scores"])
        candidates = tables.read("candidates", entry["candidates"])
        costs, anchors = (tables.read(k, entry[k]) for k in ("costs", "anchors"))
        per = anchor_metrics(scores, costs, anchors)
        row = summarise_anchors(per, settings["level"], settings["resamples"], settings["seed"])
        counts = top_pick_families(per[per["useful"]], candidates)
        rows.append(
            {
                "env": entry["env"],
                "backbone": entry["backbone"],
                "backbone_label": entry["label"],
                "model": model_label(scores),
                **row,
                "useful_of": f"{row['useful']}/{row['anchors']}",
                "dominant_top_pick_family": counts.index[0],
                "top_pick_families": dominant(counts, row["useful"]),
            }
        )
    return rows


ENCODER_SWAP = TexSpec(
    [
        ("env", "Environment"),
        ("backbone_label", "Backbone"),
        ("useful_of", "Useful"),
        ("regret", REGRET_HEADER),
        ("wrong_rate", "Wrong rate"),
        ("hit@1", "Hit@1"),
        ("hit@3", "Hit@3"),
        ("spearman", "Spearman"),
        ("top_pick_families", "Dominant top-pick family"),
    ],
    "Controlled encoder-swap audit: only the frozen visual backbone changes (predictor, "
    "objective, candidates and training budget fixed); models trained locally in this DAG.",
    _regret,
)


def family_decomposition(entries: list[Entry]) -> Rows:
    """Per encoder-swap model: family-mean Spearman against within-family concordance."""
    rows = []
    for entry in entries:
        scores = tables.read("scores", entry["scores"])
        costs, candidates = (tables.read(k, entry[k]) for k in ("costs", "candidates"))
        rows.append(
            {
                "env": entry["env"],
                "backbone": entry["backbone"],
                "backbone_label": entry["label"],
                "model": model_label(scores),
                **family_rows(scores, costs, candidates),
            }
        )
    return rows


FAMILY_DECOMPOSITION = TexSpec(
    [
        ("env", "Environment"),
        ("backbone_label", "Backbone"),
        ("spearman", "Spearman"),
        ("family_mean_spearman", "Family-mean Spearman"),
        ("within_family_concordance", "Within-family concordance"),
        ("top_pick_families", "Top-pick families"),
    ],
    "Between- vs within-family rank signal over useful anchors (0.5 = no signal).",
)


def topology_stress(entries: list[Entry], settings: dict[str, Any]) -> Rows:
    """Table 5: terminal-distance scorers against the breadth-first true cost."""
    rows = []
    for entry in entries:
        scores, row = summarise_entry(entry, settings)
        klass = scores.schema.metadata[b"scorer_class"].decode()
        rows.append({"env": entry["env"], "scorer": entry["scorer"], "scorer_class": klass, **row})
    return rows


TOPOLOGY_STRESS = TexSpec(
    [
        ("env", "Environment"),
        ("scorer", "Scorer"),
        ("anchors", "Anchors"),
        ("regret", REGRET_HEADER),
        ("wrong_rate", "Wrong rate"),
        ("hit@1", "Hit@1"),
        ("spearman", "Spearman"),
    ],
    "Topology-stress diagnosis (diagnostic scorers read executed terminals by design; "
    "no training, no selection).",
    _regret,
)

UNDERTRAINING_MEANS = {
    "mean_top1_regret": "top1_regret",
    "wrong_rate": "wrong",
    "hit@1": "hit@1",
    "hit@3": "hit@3",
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
