"""The CEM-style finite-budget audit: mean regret of each scorer's top pick among B random
candidates, per domain x scorer x B, and whether the scorers' order holds at every B
(arcbench.audit.budget)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.audit.budget import budget_rows
from arcbench.infra.job import job
from arcbench.report.writers import to_csv

with job(snakemake) as j:
    rows = budget_rows(snakemake.params.entries, snakemake.params.settings)
    j.write_bytes(snakemake.output[0], to_csv(rows))
