"""Diagnostic terminal-distance scores of a pool (topology stress): they read the executed
terminals by design, and every table they write says so (scorer class `diagnostic`)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.formats import tables
from arcbench.infra.job import job
from arcbench.models import scorers

with job(snakemake) as j:
    anchors = tables.read("anchors", snakemake.input.anchors)
    costs = tables.read("costs", snakemake.input.costs)
    source = {
        "name": "diagnostic",
        "source": "executed terminals (no model)",
        "predictor_sha256": "",
        "encoder_sha256": "",
    }
    for name, path in zip(snakemake.params.scorers, snakemake.output, strict=True):
        scorer = scorers.get(name)
        values = scorers.score_terminals(anchors, costs, scorer)
        j.write_bytes(path, scorers.score_table(costs, values, scorer, source))
