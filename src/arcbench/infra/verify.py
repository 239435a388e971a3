"""Whole-store verification: every object re-hashed, and every live result's bytes accounted for.

Re-hashing alone forgets what it quarantined: the next run would say "0 corrupt" while a result's
only durable copy is gone. So verification also walks the latest run record of every job and
checks that each output (and the record itself) is in the store:

- missing, but the results file still holds exactly those bytes: the object is restored from it;
- missing, and the results file is gone or holds other bytes: reported as missing (exit 1), and
  a mismatching results file is moved into the store's `quarantine/results/` (never deleted), so
  that the next `snakemake` run sees the output missing and rebuilds it.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

from arcbench.infra.records import Records
from arcbench.infra.store import Store, VerifyReport, sha256_file


@dataclass
class LiveReport:
    """Outcome of `verify_live`: the object re-hash, and what live results lacked."""

    objects: VerifyReport
    restored: list[str] = field(default_factory=list)  # results paths whose object was re-put
    missing: list[str] = field(default_factory=list)  # results paths (or records) with no copy
    moved: list[tuple[str, Path]] = field(default_factory=list)  # results file -> quarantine

    @property
    def ok(self) -> bool:
        return self.objects.ok and not self.missing


def _dangling_records(records: Records) -> list[str]:
    """Jobs whose latest record object is gone (their pointer names a record the store lacks)."""
    if not records.runs_dir.is_dir():
        return []
    return [
        f"run record of {pointer.parent.name}/{pointer.stem}"
        for pointer in sorted(records.runs_dir.glob("*/*.json"))
        if not records.store.has(json.loads(pointer.read_bytes())["record"])
    ]


def verify_live(store: Store, workdir: Path | None = None) -> LiveReport:
    """Re-hash the store, then account for every output of every job's latest record (paths
    relative to `workdir`, the workflow's working directory)."""
    workdir = workdir or Path.cwd()
    report = LiveReport(objects=store.verify())
    records = Records(store)
    report.missing += _dangling_records(records)
    for _, record in records.latest():
        for out in record["outputs"]:
            if store.has(out["sha256"]):
                continue
            path = workdir / out["path"]
            if path.is_file() and sha256_file(path) == out["sha256"]:
                store.put_file(path)
                report.restored.append(out["path"])
                continue
            report.missing.append(out["path"])
            if path.is_file():
                aside = store.root / "quarantine" / "results" / out["path"]
                aside.parent.mkdir(parents=True, exist_ok=True)
                os.replace(path, aside)
                report.moved.append((out["path"], aside))
    return report
