"""A paper figure (PDF and PNG) from the result table it plots (arcbench.report.figures)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.report.figures import draw

with job(snakemake) as j:
    pdf, png = draw(snakemake.wildcards.figure, snakemake.input[0])
    j.write_bytes(snakemake.output.pdf, pdf)
    j.write_bytes(snakemake.output.png, png)
