"""The rows of the encoder-swap tables: Table 3 (per env x frozen backbone, the rankability
summary and the dominant top-pick family) and the family decomposition of each model's rank
signal. Apart from `arcbench.report.rows` so that an edit to the decomposition reruns these
two tables only.
"""

from __future__ import annotations

from typing import Any

from arcbench.audit.decomposition import dominant, family_rows, top_pick_families
from arcbench.audit.summaries import anchor_metrics, model_label, summarise_anchors
from arcbench.formats import tables
from arcbench.report.rows import REGRET_HEADER, Entry, Rows, regret_cells
from arcbench.report.writers import TexSpec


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
                "key": entry["key"],  # the paper rows it is compared with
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
    "objective, candidates and training budget fixed). Each row names its backbone: a local "
    "stand-in, or a released encoder under a predictor trained in this DAG.",
    regret_cells,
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
                "key": entry["key"],  # the paper rows it is compared with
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
