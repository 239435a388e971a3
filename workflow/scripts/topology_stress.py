"""Table 5: terminal-Euclidean and terminal-Manhattan ranking against the breadth-first
true cost on U-Maze and MiniGrid FourRooms.
(rows: arcbench.report.rows.topology_stress)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    table = rows.topology_stress(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, table, rows.TOPOLOGY_STRESS)
