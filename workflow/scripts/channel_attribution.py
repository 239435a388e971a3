"""Which channel plans: every pair of an env's closed-loop runs (objectives, the proprio-only
control, the floors) on their paired k=1 episodes (rows: arcbench.report.masking_rows.attribution)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import masking_rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    rows = masking_rows.attribution(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, rows, masking_rows.ATTRIBUTION)
