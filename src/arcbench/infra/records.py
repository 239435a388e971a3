"""Run records and their indexes: for any artifact's bytes, the jobs that wrote them.

Each job writes one record (a store object, canonical JSON) holding its rule, wildcards, params,
code fingerprint, inputs and outputs by SHA-256, git state, package versions, the
`environment.lock` hash, platform, threads and times (`arcbench.infra.job` builds it). Two
indexes make it walkable (`arcbench.infra.lineage` walks them):

    runs/<rule>/<key>.json                 latest record of a job (key = hash of rule + wildcards)
    index/sha256/ab/<output sha>/<record>  every record that produced those bytes
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterator
from typing import Any

from arcbench.infra.atomicio import atomic_write_bytes
from arcbench.infra.errors import NotAnArtifact
from arcbench.infra.store import Store, sha256_file

RECORD_SCHEMA = "arcbench.run/1"


def canonical_json(obj: Any) -> bytes:
    """Sorted-key, compact JSON: the same record always gives the same bytes (and hash)."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str).encode()


def job_key(rule: str, wildcards: dict[str, str]) -> str:
    """Stable name of a job: its rule plus wildcard values."""
    return hashlib.sha256(canonical_json({"rule": rule, "wildcards": wildcards})).hexdigest()[:24]


class Records:
    """Run records kept in a `Store`, with the two indexes described in the module docstring."""

    def __init__(self, store: Store) -> None:
        self.store = store
        self.runs_dir = store.root / "runs"
        self.index_dir = store.root / "index" / "sha256"

    def save(self, record: dict[str, Any]) -> str:
        """Store a finished record and index it by each output hash; return the record's hash."""
        rec_sha = self.store.put_bytes(canonical_json(record))
        for out in record["outputs"]:
            entry = self.index_dir / out["sha256"][:2] / out["sha256"] / rec_sha
            entry.parent.mkdir(parents=True, exist_ok=True)
            entry.touch()
        pointer = (
            self.runs_dir / record["rule"] / f"{job_key(record['rule'], record['wildcards'])}.json"
        )
        atomic_write_bytes(pointer, canonical_json({"record": rec_sha}))
        return rec_sha

    def load(self, rec_sha: str) -> dict[str, Any]:
        return json.loads(self.store.read_bytes(rec_sha))

    def producers(self, sha: str) -> list[tuple[str, dict[str, Any]]]:
        """Every stored record that wrote bytes with this hash, newest first."""
        folder = self.index_dir / sha[:2] / sha
        if not folder.is_dir():
            return []
        found = [
            (entry.name, self.load(entry.name))
            for entry in folder.iterdir()
            if self.store.has(entry.name)
        ]
        return sorted(found, key=lambda item: item[1]["end"], reverse=True)

    def producer(self, path: str) -> tuple[str, dict[str, Any]]:
        """The latest record that wrote the current bytes of `path` at that path."""
        sha = sha256_file(path)
        for rec_sha, record in self.producers(sha):
            if any(o["path"] == path and o["sha256"] == sha for o in record["outputs"]):
                return rec_sha, record
        raise NotAnArtifact(
            f"{path}: no run record in store {self.store.root} wrote these bytes (sha256 {sha}) "
            "at this path; it was not produced by this workflow, or it was changed since"
        )

    def latest(self) -> Iterator[tuple[str, dict[str, Any]]]:
        """The latest record of every job ever run."""
        if not self.runs_dir.is_dir():
            return
        for pointer in sorted(self.runs_dir.glob("*/*.json")):
            rec_sha = json.loads(pointer.read_bytes())["record"]
            if self.store.has(rec_sha):
                yield rec_sha, self.load(rec_sha)

    def prune_dangling(self) -> None:
        """Drop index entries and pointers whose record object is gone (after a sweep)."""
        if self.index_dir.is_dir():
            for entry in self.index_dir.glob("*/*/*"):
                if not self.store.has(entry.name):
                    entry.unlink()
            for folder in self.index_dir.glob("*/*"):
                if folder.is_dir() and not any(folder.iterdir()):
                    folder.rmdir()
        if self.runs_dir.is_dir():
            for pointer in self.runs_dir.glob("*/*.json"):
                if not self.store.has(json.loads(pointer.read_bytes())["record"]):
                    pointer.unlink()
