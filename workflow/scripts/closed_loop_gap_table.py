"""The closed-loop gap table: each planner against raw CEM on the same episodes, and the
probe's online agreement with the world model (rows: arcbench.report.gap_rows)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import gap_rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    rows = gap_rows.closed_loop_gap(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, rows, gap_rows.CLOSED_LOOP_GAP)
