"""Choose the probe and the hard baseline on `val` (fitted on `train`); the selection and its
hash. Reads train and val only."""

import json

from arcbench import probe, tables
from arcbench.probe_pipeline import load, selection
from arcbench.provenance import job

with job(snakemake) as j:
    p = snakemake.params.probe
    result = selection(
        snakemake.wildcards.env,
        probe.expand_grid(p["grid"]),
        probe.expand_grid(p["hard"]),
        load(snakemake.input, "train"),
        tables.read("costs", snakemake.input.train_costs),
        load(snakemake.input, "val"),
        tables.read("costs", snakemake.input.val_costs),
        snakemake.params.seed,
        snakemake.threads,
    )
    for kind, rows in result["validation"].items():
        for row in rows:
            print(f"val {kind:<5} {row['id']:<40} regret {row['mean_top1_regret']:.4f}")
    print(f"selected: probe {probe.spec_id(result['probe'])}, hard {probe.spec_id(result['hard'])}")
    text = json.dumps(result, indent=2, sort_keys=True) + "\n"
    j.write_bytes(snakemake.output[0], text.encode())
