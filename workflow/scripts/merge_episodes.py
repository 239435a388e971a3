"""A closed-loop study's episodes and trajectories from its per-seed jobs, in the order and
bytes one job over every seed writes (arcbench.planning.shards)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import numpy as np

from arcbench.formats import tables
from arcbench.infra.job import job
from arcbench.planning.shards import merge

with job(snakemake) as j:
    shard_tables = [(f, tables.read("episodes", f)) for f in snakemake.input.episodes]
    trajectories = []
    for f in snakemake.input.trajectories:
        with np.load(f) as data:
            trajectories.append({name: data[name] for name in data.files})
    table, stacked = merge(snakemake.wildcards.model, shard_tables, trajectories)
    j.write_bytes(snakemake.output.episodes, table)
    j.write_bytes(snakemake.output.trajectories, stacked)
    rows = sum(t.num_rows for _, t in shard_tables)
    print(f"{len(shard_tables)} seeds merged: {rows} episodes")
