"""The undertraining control: the predictor retrained for an epoch sweep, each variant scored
on the same candidates and compared, anchor by anchor, with the largest budget (rows:
arcbench.report.rows.undertraining)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import rows
from arcbench.report.writers import to_csv

with job(snakemake) as j:
    table = rows.undertraining(snakemake.params.entries, snakemake.params.settings)
    j.write_bytes(snakemake.output[0], to_csv(table))
