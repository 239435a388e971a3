"""results/summary.md from the paper comparison and the tables' run records
(arcbench.report.summary)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from pathlib import Path

from arcbench.infra.job import job
from arcbench.infra.records import Records
from arcbench.report.summary import summary

with job(snakemake) as j:
    records = Records(j.store)
    code = {
        name: records.producer(path)[1]["code"] for name, path in snakemake.params.tables.items()
    }
    text = summary(
        Path(snakemake.input.comparison).read_text(),
        snakemake.params.scale,
        snakemake.params.config_sha256,
        code,
    )
    j.write_bytes(snakemake.output[0], text.encode())
