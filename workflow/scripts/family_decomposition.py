"""Family decomposition of each encoder-swap model's rank signal: family-mean Spearman against
within-family concordance (rows: arcbench.report.swap_rows.family_decomposition)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import swap_rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    table = swap_rows.family_decomposition(snakemake.params.entries)
    write_table(j, snakemake.output, table, swap_rows.FAMILY_DECOMPOSITION)
