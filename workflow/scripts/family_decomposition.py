"""Family decomposition of each encoder-swap model's rank signal: family-mean Spearman against
within-family concordance (rows: arcbench.report.rows.family_decomposition)."""

from arcbench.infra.job import job
from arcbench.report import rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    table = rows.family_decomposition(snakemake.params.entries)
    write_table(j, snakemake.output, table, rows.FAMILY_DECOMPOSITION)
