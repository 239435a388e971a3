"""The CEM-style finite-budget audit: mean regret of each scorer's top pick among B random
candidates, per domain x scorer x B, and whether the scorers' order holds at every B."""

from arcbench import metrics, tables
from arcbench.budget import anchor_regrets, summary
from arcbench.provenance import job
from arcbench.report import to_csv
from arcbench.runtime import rng

with job(snakemake) as j:
    s = snakemake.params.settings
    rows = []
    for entry in snakemake.params.entries:
        costs = tables.read("costs", entry["costs"])
        frame = None
        for scorer, path in entry["scores"].items():
            joined = metrics.joined(tables.read("scores", path), costs).rename(
                columns={"score": scorer}
            )
            frame = (
                joined
                if frame is None
                else frame.merge(
                    joined[["anchor_id", "cand_id", scorer]], on=["anchor_id", "cand_id"]
                )
            )
        per = anchor_regrets(
            frame,
            list(entry["scores"]),
            s["sizes"],
            s["draws"],
            rng(s["seed"], "budget", entry["env"]),
        )
        table, holds = summary(per, s["level"], s["resamples"], s["seed"])
        every = all(holds.values())
        for row in table:
            rows.append({"env": entry["env"], **row, "order_holds_at_every_budget": every})
        print(entry["env"], holds)
    j.write_bytes(snakemake.output[0], to_csv(rows))
