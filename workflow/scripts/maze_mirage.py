"""Strong-Mirage anchors of the maze domains (PointMaze, Wall) under the audited model."""

from arcbench.audits import model_label, summarise_entry
from arcbench.provenance import job
from arcbench.report import to_csv, to_tex

COLUMNS = [
    ("env", "Environment"),
    ("model", "Model + scorer"),
    ("mirage", "Strong-Mirage anchors"),
    ("pct", "\\%"),
]

with job(snakemake) as j:
    settings = snakemake.params.settings
    rows = []
    for entry in snakemake.params.entries:
        scores, row = summarise_entry(entry, settings)
        rows.append(
            {
                "env": entry["env"],
                "model": model_label(scores),
                "anchors": row["anchors"],
                "useful": row["useful"],
                "strong_mirage_anchors": row["strong_mirage_anchors"],
                "strong_mirage_rate": row["strong_mirage_rate"],
            }
        )
    j.write_bytes(snakemake.output.csv, to_csv(rows))
    for row in rows:
        row["mirage"] = f"{row['strong_mirage_anchors']}/{row['useful']}"
        row["pct"] = f"{100 * row['strong_mirage_rate']:.1f}"
    caption = "Strong-Mirage anchors (n/useful) on the held-out maze pools."
    j.write_bytes(snakemake.output.tex, to_tex(rows, COLUMNS, caption))
