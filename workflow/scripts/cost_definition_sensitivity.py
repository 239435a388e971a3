"""Table 2's columns under this project's true cost and the official evaluation's
(rows: arcbench.report.rows.cost_definition_sensitivity)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    table = rows.cost_definition_sensitivity(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, table, rows.COST_DEFINITION_SENSITIVITY)
