"""The undertraining control: the predictor retrained for an epoch sweep, each variant scored
on the same candidates; metrics over useful anchors."""

from arcbench import metrics, tables
from arcbench.provenance import job
from arcbench.report import to_csv

with job(snakemake) as j:
    rows = []
    for entry in snakemake.params.entries:
        scores = tables.read("scores", entry["scores"])
        costs = tables.read("costs", entry["costs"])
        anchors = metrics.per_anchor(metrics.joined(scores, costs))
        useful = anchors[anchors["useful"]]
        rows.append(
            {
                "env": entry["env"],
                "predictor_epochs": entry["epochs"],
                "model_source": scores.schema.metadata[b"model_source"].decode(),
                "anchors": len(anchors),
                "useful": len(useful),
                "mean_top1_regret": useful["top1_regret"].mean(),
                "wrong_rate": useful["wrong"].mean(),
                "hit@1": useful["hit@1"].mean(),
                "hit@3": useful["hit@3"].mean(),
            }
        )
    rows.sort(key=lambda r: (r["env"], r["predictor_epochs"]))
    j.write_bytes(snakemake.output[0], to_csv(rows))
