"""The selection audit: per probe domain, the validation-selected probe, every alternative's
validation and held-out regret, and whether a held-out-best alternative existed (reported, not
adopted)."""

import json
from pathlib import Path

from arcbench import tables
from arcbench.provenance import job
from arcbench.repair import selection_audit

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
    text = json.dumps(report, indent=2, sort_keys=True) + "\n"
    j.write_bytes(snakemake.output[0], text.encode())
