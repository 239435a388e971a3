"""Locks on the held-out test split: its anchors and candidates may never change silently.

A lock (`locks/<scale>/<env>.json`, committed) holds the SHA-256 of a canonical form of the test
split's anchors and candidates: rows in key order, floats rounded to 1e-6 (so another CPU's last
bits do not trip it). A build that would produce different ones fails, naming the split and both
hashes. Issuing or re-issuing a lock is an explicit command with a recorded reason
(`arcbench lock issue`), never a side effect of a build.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import io
import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from arcbench.infra.atomicio import atomic_write_bytes
from arcbench.infra.errors import ArcbenchError

LOCKED_SPLIT = "test"


class LockMismatch(ArcbenchError):
    """The locked split would change, or has no lock."""


def canonical_hash(parquet_bytes: bytes) -> str:
    """SHA-256 of a table's content, independent of parquet encoding and float noise < 1e-6."""
    table = pq.read_table(io.BytesIO(parquet_bytes))
    digest = hashlib.sha256()
    for name in table.column_names:
        values = table.column(name).to_pylist()
        digest.update(
            json.dumps([name, [_canon(v) for v in values]], separators=(",", ":")).encode()
        )
    return digest.hexdigest()


def _canon(value: object) -> object:
    if isinstance(value, float):
        return float(np.round(value, 6)) + 0.0  # + 0.0 folds -0.0 into 0.0
    if isinstance(value, list):
        return [_canon(v) for v in value]
    return value


def lock_path(locks_dir: str | Path, scale: str, env: str) -> Path:
    return Path(locks_dir) / scale / f"{env}.json"


def check(
    locks_dir: str | Path, scale: str, env: str, anchors: bytes, candidates: bytes
) -> dict[str, str]:
    """Raise `LockMismatch` unless the test split matches its lock; return the hashes."""
    hashes = {
        "anchors_sha256": canonical_hash(anchors),
        "candidates_sha256": canonical_hash(candidates),
    }
    path = lock_path(locks_dir, scale, env)
    if not path.is_file():
        raise LockMismatch(
            f"{path}: no lock for the '{LOCKED_SPLIT}' split of {env} at scale {scale}; this build would lock "
            f"anchors {hashes['anchors_sha256']} and candidates {hashes['candidates_sha256']}. Issue it explicitly: "
            f"arcbench lock issue --env {env} --scale {scale} --reason '...'"
        )
    lock = json.loads(path.read_text())
    for key, actual in hashes.items():
        if lock[key] != actual:
            raise LockMismatch(
                f"{path}: the locked '{LOCKED_SPLIT}' split of {env} (scale {scale}) would change: "
                f"{key.removesuffix('_sha256')} locked {lock[key]}, this build {actual}. If the change is intended, "
                f"re-issue the lock with a reason: arcbench lock issue --env {env} --scale {scale} --reason '...'"
            )
    return hashes


def issue(
    locks_dir: str | Path, scale: str, env: str, anchors: bytes, candidates: bytes, reason: str
) -> Path:
    """Write (or re-write) a lock, recording why and what it replaced."""
    if not reason.strip():
        raise LockMismatch("a lock needs a reason (--reason)")
    path = lock_path(locks_dir, scale, env)
    previous = json.loads(path.read_text()) if path.is_file() else None
    lock = {
        "env": env,
        "scale": scale,
        "split": LOCKED_SPLIT,
        "anchors_sha256": canonical_hash(anchors),
        "candidates_sha256": canonical_hash(candidates),
        "reason": reason,
        "issued": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        "replaces": None
        if previous is None
        else {k: previous[k] for k in ("anchors_sha256", "candidates_sha256", "issued", "reason")},
    }
    atomic_write_bytes(path, (json.dumps(lock, indent=2, sort_keys=True) + "\n").encode())
    return path


class SecondEvaluation(ArcbenchError):
    """The locked test split was already evaluated under a different selection."""


def evaluate_once(registry: str | Path, env: str, split_sha: str, selection_sha: str) -> Path:
    """Register the one evaluation of a locked test split (keyed by its content hash) under a
    selection (keyed by its hash). The same selection again passes (a rerun reproduces the same
    numbers); a different one is refused, because choosing among selections after seeing test
    results is selection on the test split."""
    path = Path(registry) / env / f"{split_sha}.json"
    if path.is_file():
        first = json.loads(path.read_text())
        if first["selection_sha256"] != selection_sha:
            raise SecondEvaluation(
                f"{path}: the locked '{LOCKED_SPLIT}' split of {env} (content {split_sha[:16]}) was "
                f"already evaluated under selection {first['selection_sha256'][:16]} "
                f"({first['registered']}); this selection {selection_sha[:16]} differs. A test split "
                "is evaluated once per study: make every choice on 'val', or pre-register a new "
                "study with a new locked split (arcbench lock issue ... --reason)"
            )
        return path
    record = {
        "env": env,
        "split_sha256": split_sha,
        "selection_sha256": selection_sha,
        "registered": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
    }
    atomic_write_bytes(path, (json.dumps(record, indent=2, sort_keys=True) + "\n").encode())
    return path


def split_hash(anchors: str | Path, candidates: str | Path) -> str:
    """Content hash of a split (its anchors and candidates), as the locks compute it."""
    parts = [canonical_hash(Path(p).read_bytes()) for p in (anchors, candidates)]
    return hashlib.sha256("".join(parts).encode()).hexdigest()
