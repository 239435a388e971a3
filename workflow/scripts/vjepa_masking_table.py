"""Table 7: the encoder-swap closed-loop cadence audit, k=1 vs k=6 per backbone with
seed-level intervals (rows: arcbench.report.cadence_rows.vjepa_masking)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report import cadence_rows
from arcbench.report.writers import write_table

with job(snakemake) as j:
    rows = cadence_rows.vjepa_masking(snakemake.params.entries, snakemake.params.settings)
    write_table(j, snakemake.output, rows, cadence_rows.VJEPA_MASKING)
