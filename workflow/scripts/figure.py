"""A paper figure (PDF and PNG) from the result table it plots (arcbench.figures)."""

from arcbench.figures import draw
from arcbench.provenance import job

with job(snakemake) as j:
    pdf, png = draw(snakemake.wildcards.figure, snakemake.input[0])
    j.write_bytes(snakemake.output.pdf, pdf)
    j.write_bytes(snakemake.output.png, png)
