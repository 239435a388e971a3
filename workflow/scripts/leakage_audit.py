"""Leakage audit of the jobs behind a set of score tables (and, later, probe outputs): their
declared inputs and the files they opened at the OS level hold no forbidden costs artifact."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import json

import pyarrow.parquet as pq

from arcbench.audit.leakage import Audited, LeakDetected, audit, describe
from arcbench.infra.job import job
from arcbench.infra.records import Records

with job(snakemake) as j:
    records = Records(j.store)
    audited = []
    for path in snakemake.input:
        rec_sha, record = records.producer(path)
        metadata = (pq.read_schema(path).metadata or {}) if path.endswith(".parquet") else {}
        klass = metadata.get(b"scorer_class", b"").decode() or None
        audited.append(Audited(path, rec_sha, record, klass))
    scope = "/".join(v for k, v in snakemake.wildcards.items() if k in ("model", "env"))
    report = {"scope": scope or "all", **audit(audited, records)}
    print(json.dumps(report, indent=2, sort_keys=True))
    if not report["ok"]:
        raise LeakDetected(f"{len(report['leaks'])} leak(s):\n" + describe(report["leaks"]))
    j.write_json(snakemake.output[0], report)
