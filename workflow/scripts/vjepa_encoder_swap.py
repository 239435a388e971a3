"""Table 3: per environment x frozen backbone, the rankability summary and the dominant
top-pick family.
(rows: arcbench.report.swap_rows.encoder_swap)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import swap_rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    table = swap_rows.encoder_swap(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, table, swap_rows.ENCODER_SWAP)
