"""Test-split locks: a changed split fails naming the split and both hashes; issuing is explicit."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from arcbench.formats import tables
from arcbench.pools import locks


def _anchors(value: float) -> bytes:
    return tables.to_bytes(
        "anchors",
        {
            "env": ["wall"],
            "split": ["test"],
            "seed": [0],
            "anchor_id": [0],
            "start": [[value, 1.0]],
            "goal": [[2.0, 2.0]],
        },
    )


def _cands() -> bytes:
    return tables.to_bytes(
        "candidates",
        {"anchor_id": [0], "cand_id": [0], "family": ["zero_action"], "actions": [[0.0, 0.0]]},
    )


def test_missing_lock_is_an_error_with_instructions(tmp_path: Path) -> None:
    with pytest.raises(
        locks.LockMismatch, match=r"no lock for the 'test' split of wall.*arcbench lock issue"
    ):
        locks.check(tmp_path, "smoke", "wall", _anchors(1.0), _cands())


def test_changed_split_fails_naming_both_hashes(tmp_path: Path) -> None:
    locks.issue(tmp_path, "smoke", "wall", _anchors(1.0), _cands(), reason="first")
    locked = json.loads((tmp_path / "smoke" / "wall.json").read_text())["anchors_sha256"]
    locks.check(tmp_path, "smoke", "wall", _anchors(1.0), _cands())
    changed = _anchors(1.5)
    with pytest.raises(locks.LockMismatch) as info:
        locks.check(tmp_path, "smoke", "wall", changed, _cands())
    message = str(info.value)
    assert (
        "'test' split of wall" in message
        and locked in message
        and locks.canonical_hash(changed) in message
    )


def test_float_noise_below_1e6_does_not_trip_the_lock(tmp_path: Path) -> None:
    locks.issue(tmp_path, "smoke", "wall", _anchors(1.0), _cands(), reason="first")
    locks.check(tmp_path, "smoke", "wall", _anchors(1.0 + 1e-12), _cands())


def test_reissue_records_reason_and_what_it_replaced(tmp_path: Path) -> None:
    first = locks.issue(tmp_path, "smoke", "wall", _anchors(1.0), _cands(), reason="first")
    old = json.loads(first.read_text())
    locks.issue(tmp_path, "smoke", "wall", _anchors(2.0), _cands(), reason="new anchor sampler")
    new = json.loads(first.read_text())
    assert (
        new["reason"] == "new anchor sampler"
        and new["replaces"]["anchors_sha256"] == old["anchors_sha256"]
    )
    with pytest.raises(locks.LockMismatch, match="needs a reason"):
        locks.issue(tmp_path, "smoke", "wall", _anchors(2.0), _cands(), reason=" ")
