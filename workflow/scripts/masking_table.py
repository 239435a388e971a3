"""Table 6: closed-loop masking, k=1 vs k=6 on paired episodes (rows:
arcbench.report.masking_rows.masking)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import masking_rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    rows = masking_rows.masking(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, rows, masking_rows.MASKING)
