"""The selection audit: per probe domain, the validation-selected probe, every alternative's
validation and held-out regret, and whether a held-out-best alternative existed (reported, not
adopted)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import json
from pathlib import Path

from arcbench.formats import tables
from arcbench.infra.job import job
from arcbench.probe.repair import selection_audit

with job(snakemake) as j:
    report = []
    for entry in snakemake.params.entries:
        selection = json.loads(Path(entry["selection"]).read_text())
        report.append(
            selection_audit(
                selection,
                tables.read("alternatives", entry["alternatives"]),
                tables.read("costs", entry["costs"]),
            )
        )
    j.write_json(snakemake.output[0], report)
