"""Figure 5's table: success against the replan interval k (the first seed's sweep) and the
pooled k=1 / k=6 confirmation with Wilson intervals (arcbench.report.masking_rows.replan_k)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import masking_rows
from arcbench.report.writers import to_csv

with job(snakemake) as j:
    rows = masking_rows.replan_k(snakemake.params.entries, snakemake.params.settings)
    j.write_bytes(snakemake.output[0], to_csv(rows))
