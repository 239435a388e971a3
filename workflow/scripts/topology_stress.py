"""Table 5: the topology-stress diagnosis - terminal-Euclidean and terminal-Manhattan ranking
against the breadth-first true cost on U-Maze and MiniGrid FourRooms."""

from arcbench.audits import regret_cell, summarise_entry
from arcbench.provenance import job
from arcbench.report import to_csv, to_tex

COLUMNS = [
    ("env", "Environment"),
    ("scorer", "Scorer"),
    ("anchors", "Anchors"),
    ("regret", "Mean top-1 regret [95\\% CI]"),
    ("wrong_rate", "Wrong rate"),
    ("hit@1", "Hit@1"),
    ("spearman", "Spearman"),
]

with job(snakemake) as j:
    s = snakemake.params.settings
    rows = []
    for entry in snakemake.params.entries:
        scores, row = summarise_entry(entry, s)
        klass = scores.schema.metadata[b"scorer_class"].decode()
        rows.append({"env": entry["env"], "scorer": entry["scorer"], "scorer_class": klass, **row})
    j.write_bytes(snakemake.output.csv, to_csv(rows))
    for row in rows:
        row["regret"] = regret_cell(row)
    caption = (
        "Topology-stress diagnosis (diagnostic scorers read executed terminals by design; "
        "no training, no selection)."
    )
    j.write_bytes(snakemake.output.tex, to_tex(rows, COLUMNS, caption))
