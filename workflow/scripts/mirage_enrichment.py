"""The Mirage enrichment of rescue: rescued fraction among high- vs low-prior-Mirage episodes
(rows: arcbench.report.masking_rows.enrichment)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import masking_rows
from arcbench.report.writers import to_csv

with job(snakemake) as j:
    rows = masking_rows.enrichment(snakemake.params.entries, snakemake.params.settings)
    j.write_bytes(snakemake.output[0], to_csv(rows))
