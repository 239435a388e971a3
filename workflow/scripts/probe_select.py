"""Choose the probe and the hard baseline on `val` (fitted on `train`); the selection and its
hash. Reads train and val only."""

from arcbench.infra.job import job, trace_before_imports

trace_before_imports(snakemake)  # first: the imports below would otherwise run twice

from arcbench.formats import tables
from arcbench.probe import models as probe
from arcbench.probe.pipeline import load, selection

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
        j.threads,
    )
    for kind, rows in result["validation"].items():
        for row in rows:
            print(f"val {kind:<5} {row['id']:<40} regret {row['mean_top1_regret']:.4f}")
    print(f"selected: probe {probe.spec_id(result['probe'])}, hard {probe.spec_id(result['hard'])}")
    j.write_json(snakemake.output[0], result)
