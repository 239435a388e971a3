"""Garbage collection: objects outside the lineage of the files kept are removed, under a lock.

The live set is every object in the transitive lineage (bytes and run records) of the files now
under the given roots (`results/`, `resources/`), so removing a result never loses what another
still needs.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from arcbench.infra.records import Records
from arcbench.infra.store import Store, sha256_file


def live_objects(store: Store, roots: Iterable[Path]) -> set[str]:
    """Every object in the transitive lineage of the given files (their bytes and records)."""
    records = Records(store)
    keep: set[str] = set()
    todo = [sha256_file(p) for p in roots if p.is_file()]
    while todo:
        sha = todo.pop()
        if sha in keep:
            continue
        keep.add(sha)
        for rec_sha, record in records.producers(sha):
            keep.add(rec_sha)
            todo.extend(i["sha256"] for i in record["inputs"])
    return keep


def gc(store: Store, root_dirs: Iterable[Path], dry_run: bool = True) -> list[str]:
    """Remove objects outside the lineage of the files now under `root_dirs`.

    The live set is computed while holding the store's exclusive lock, and jobs hold the shared
    lock while they run, so no object of a job in flight can be collected.
    """
    files = sorted(p for d in root_dirs if d.is_dir() for p in d.rglob("*") if p.is_file())
    doomed = store.sweep(lambda: live_objects(store, files), dry_run=dry_run)
    if not dry_run:
        Records(store).prune_dangling()
    return doomed
