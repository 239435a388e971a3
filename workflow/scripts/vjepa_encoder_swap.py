"""Table 3: per environment x frozen backbone (predictor, objective, candidates and budget fixed),
the rankability summary and the dominant top-pick family."""

from arcbench import tables
from arcbench.audits import anchor_metrics, model_label, regret_cell, summarise_anchors
from arcbench.decomposition import dominant, top_pick_families
from arcbench.provenance import job
from arcbench.report import to_csv, to_tex

COLUMNS = [
    ("env", "Environment"),
    ("backbone_label", "Backbone"),
    ("useful_of", "Useful"),
    ("regret", "Mean top-1 regret [95\\% CI]"),
    ("wrong_rate", "Wrong rate"),
    ("hit@1", "Hit@1"),
    ("hit@3", "Hit@3"),
    ("spearman", "Spearman"),
    ("top_pick_families", "Dominant top-pick family"),
]

with job(snakemake) as j:
    settings = snakemake.params.settings
    rows = []
    for entry in snakemake.params.entries:
        scores = tables.read("scores", entry["scores"])
        candidates = tables.read("candidates", entry["candidates"])
        per = anchor_metrics(
            scores, tables.read("costs", entry["costs"]), tables.read("anchors", entry["anchors"])
        )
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
    j.write_bytes(snakemake.output.csv, to_csv(rows))
    for row in rows:
        row["regret"] = regret_cell(row)
    caption = (
        "Controlled encoder-swap audit: only the frozen visual backbone changes (predictor, "
        "objective, candidates and training budget fixed); models trained locally in this DAG."
    )
    j.write_bytes(snakemake.output.tex, to_tex(rows, COLUMNS, caption))
