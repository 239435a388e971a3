"""Strong-Mirage anchors of the maze domains (PointMaze, Wall) under the audited model.
(rows: arcbench.report.rows.maze_mirage)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    table = rows.maze_mirage(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, table, rows.MAZE_MIRAGE)
