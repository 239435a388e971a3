"""Table 4: per probe domain, the hard baseline, the probe, the raw latent scorer and the
negative control on the locked test split (arcbench.probe.table)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.probe.table import REPAIR, repair_rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    rows = repair_rows(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, rows, REPAIR)
