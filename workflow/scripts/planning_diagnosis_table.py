"""The planning diagnosis table: why k=1 success sits near the floor, model vs planner budget
vs success threshold (rows: arcbench.report.masking_rows.diagnosis)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import masking_rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    rows = masking_rows.diagnosis(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, rows, masking_rows.DIAGNOSIS)
