"""Our datasets' statistics beside the released DATA_STATS
(rows: arcbench.report.stats_rows.data_stats_comparison)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import stats_rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    table = stats_rows.data_stats_comparison(
        dict(snakemake.input.items()), snakemake.params.official
    )
    write_table(j, snakemake.output, table, stats_rows.DATA_STATS_COMPARISON)
