"""Every cell the paper reports in the audit tables, the paper's number next to ours."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import pandas as pd

from arcbench.audit.comparison import compare, primary_rows, read_paper
from arcbench.infra.job import job
from arcbench.report.writers import to_csv

with job(snakemake) as j:
    ours = {  # the closed loop's models under the primary objective (the paper's rows)
        name: primary_rows(pd.read_csv(path), snakemake.params.objective)
        for name, path in snakemake.params.tables.items()
    }
    j.write_bytes(
        snakemake.output[0],
        to_csv(compare(read_paper(snakemake.input.paper), ours).to_dict("records")),
    )
