"""Family decomposition of each encoder-swap model's rank signal: family-mean Spearman against
within-family concordance (0.5 = no signal), and the dominant top-pick family."""

from arcbench import tables
from arcbench.audits import model_label
from arcbench.decomposition import family_rows
from arcbench.provenance import job
from arcbench.report import to_csv, to_tex

COLUMNS = [
    ("env", "Environment"),
    ("backbone_label", "Backbone"),
    ("spearman", "Spearman"),
    ("family_mean_spearman", "Family-mean Spearman"),
    ("within_family_concordance", "Within-family concordance"),
    ("top_pick_families", "Top-pick families"),
]

with job(snakemake) as j:
    rows = []
    for entry in snakemake.params.entries:
        scores = tables.read("scores", entry["scores"])
        row = family_rows(
            scores,
            tables.read("costs", entry["costs"]),
            tables.read("candidates", entry["candidates"]),
        )
        rows.append(
            {
                "env": entry["env"],
                "backbone": entry["backbone"],
                "backbone_label": entry["label"],
                "model": model_label(scores),
                **row,
            }
        )
    j.write_bytes(snakemake.output.csv, to_csv(rows))
    caption = "Between- vs within-family rank signal over useful anchors (0.5 = no signal)."
    j.write_bytes(snakemake.output.tex, to_tex(rows, COLUMNS, caption))
