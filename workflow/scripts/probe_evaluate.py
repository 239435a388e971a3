"""Evaluate the selection once on the locked test split: test-split scores of the probe, the hard
baseline and the negative control (no test costs are read), registered against the selection."""

from arcbench.infra.job import job, trace_before_imports

trace_before_imports(snakemake)  # first: the imports below would otherwise run twice

import json
from pathlib import Path

from arcbench.formats import tables
from arcbench.pools import locks
from arcbench.probe import models as probe
from arcbench.probe.pipeline import (
    alternatives_table,
    evaluation,
    load,
    score_tables,
    terminals_table,
)

with job(snakemake) as j:
    chosen = json.loads(Path(snakemake.input.selection).read_text())
    test = load(snakemake.input, "test")
    split_sha = locks.split_hash(snakemake.input.test_anchors, snakemake.input.test_candidates)
    registered = locks.evaluate_once(
        j.store.root / "evaluations", snakemake.wildcards.env, split_sha, chosen["selection_sha256"]
    )
    print(f"test evaluation registered: {registered}")
    out = evaluation(
        chosen,
        probe.expand_grid(snakemake.params.probe["grid"]),
        load(snakemake.input, "train"),
        tables.read("costs", snakemake.input.train_costs),
        test,
        chosen["seed"],
        j.threads,
    )
    for name, table in score_tables(test.candidates, out, chosen["selection_sha256"]).items():
        j.write_bytes(snakemake.output[name], table)
    j.write_bytes(
        snakemake.output.alternatives, alternatives_table(test.candidates, out["alternatives"])
    )
    j.write_bytes(snakemake.output.terminals, terminals_table(test.candidates, out["terminals"]))
