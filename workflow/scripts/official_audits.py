"""Table 2: per environment, the audited model + scorer and its rankability summary."""

from arcbench.audits import model_label, regret_cell, summarise_entry
from arcbench.provenance import job
from arcbench.report import to_csv, to_tex

COLUMNS = [
    ("env", "Environment"),
    ("model", "Model + scorer"),
    ("anchors", "Anchors"),
    ("useful", "Useful"),
    ("seeds_positive", "Seeds pos."),
    ("regret", "Mean top-1 regret [95\\% CI]"),
    ("wrong_rate", "Wrong rate"),
    ("hit@1", "Hit@1"),
]

with job(snakemake) as j:
    settings = snakemake.params.settings
    rows = []
    for entry in snakemake.params.entries:
        scores, row = summarise_entry(entry, settings)
        rows.append({"env": entry["env"], "model": model_label(scores), **row})
    j.write_bytes(snakemake.output.csv, to_csv(rows))
    for row in rows:
        row["regret"] = regret_cell(row)
    caption = "Generated-candidate scoring audits of the latent planning objective (model source named in each row)."
    j.write_bytes(snakemake.output.tex, to_tex(rows, COLUMNS, caption))
