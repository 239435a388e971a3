"""The official evaluation's cost of every executed candidate of a pool (a sensitivity)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.audit.cost_definitions import official_costs
from arcbench.formats import tables
from arcbench.infra.job import job

with job(snakemake) as j:
    anchors = tables.read("anchors", snakemake.input.anchors)
    costs = tables.read("costs", snakemake.input.costs)
    j.write_bytes(
        snakemake.output[0],
        official_costs(snakemake.wildcards.env, anchors, costs, snakemake.params.tau),
    )
