"""Table 2: per environment, the audited model + scorer and its rankability summary.
(rows: arcbench.report.rows.official_audits)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    table = rows.official_audits(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, table, rows.OFFICIAL_AUDITS)
