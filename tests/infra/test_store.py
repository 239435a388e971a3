"""The content-addressed store: atomic, read-only, deduplicated, verifiable, collectable."""

from __future__ import annotations

import hashlib
import multiprocessing as mp
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from arcbench.infra.errors import CorruptObject
from arcbench.infra.gc import gc
from arcbench.infra.job import Job
from arcbench.infra.store import Store, sha256_file


def test_put_is_content_addressed_read_only_and_deduplicated(tmp_path: Path) -> None:
    store = Store(tmp_path / "store")
    sha = store.put_bytes(b"hello")
    assert sha == hashlib.sha256(b"hello").hexdigest()
    path = store.object_path(sha)
    assert path.read_bytes() == b"hello"
    assert stat.S_IMODE(path.stat().st_mode) == 0o444
    src = tmp_path / "f.bin"
    src.write_bytes(b"hello")
    assert store.put_file(src) == sha
    assert list(store.iter_objects()) == [sha]
    assert not any((tmp_path / "store" / "tmp").iterdir())


def test_read_bytes_detects_corruption(tmp_path: Path) -> None:
    store = Store(tmp_path / "store")
    sha = store.put_bytes(b"payload")
    _flip_byte(store.object_path(sha))
    with pytest.raises(CorruptObject, match=sha):
        store.read_bytes(sha)


def test_verify_quarantines_a_flipped_byte_and_reports_it(tmp_path: Path) -> None:
    store = Store(tmp_path / "store")
    good = store.put_bytes(b"good object")
    bad = store.put_bytes(b"object to corrupt")
    assert store.verify().ok
    _flip_byte(store.object_path(bad))
    report = store.verify()
    assert not report.ok
    assert [name for name, _, _ in report.corrupt] == [bad]
    _, actual, moved = report.corrupt[0]
    assert actual == sha256_file(moved) and actual != bad
    assert moved.parent == tmp_path / "store" / "quarantine"
    assert not store.has(bad) and store.has(good)


def test_re_put_compares_the_held_copy_instead_of_writing_again(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    store = Store(tmp_path / "store")
    src = tmp_path / "f.bin"
    src.write_bytes(b"rebuilt but unchanged" * 1000)
    sha = store.put_file(src)

    def no_write(*args: object, **kwargs: object) -> None:
        raise AssertionError("a held object was written again")

    monkeypatch.setattr("arcbench.infra.store.tempfile.mkstemp", no_write)
    assert store.put_file(src) == sha


def test_re_put_over_a_corrupt_held_copy_quarantines_it_and_writes_the_bytes(
    tmp_path: Path,
) -> None:
    store = Store(tmp_path / "store")
    src = tmp_path / "f.bin"
    src.write_bytes(b"the true bytes" * 1000)
    sha = store.put_file(src)
    _flip_byte(store.object_path(sha))
    assert store.put_file(src) == sha
    assert store.read_bytes(sha) == src.read_bytes()
    (moved,) = (tmp_path / "store" / "quarantine").iterdir()
    assert moved.name.startswith(sha) and moved.read_bytes() != src.read_bytes()
    assert store.verify().ok


def test_a_file_changed_between_hash_and_copy_is_stored_as_it_is_now(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A new object is copied without a second hash; the file's stat guards that shortcut."""
    store = Store(tmp_path / "store")
    src = tmp_path / "f.bin"
    src.write_bytes(b"first bytes")

    def hash_then_rewrite(path: Path) -> str:
        sha = sha256_file(path)
        time.sleep(0.01)
        Path(path).write_bytes(b"bytes written while it was being put")
        return sha

    monkeypatch.setattr("arcbench.infra.store.sha256_file", hash_then_rewrite)
    sha = store.put_file(src)
    assert sha == hashlib.sha256(src.read_bytes()).hexdigest()
    assert store.read_bytes(sha) == b"bytes written while it was being put"
    assert store.verify().ok and not any((tmp_path / "store" / "tmp").iterdir())


def test_cli_verify_exit_codes_name_the_object(tmp_path: Path) -> None:
    store = Store(tmp_path / "store")
    sha = store.put_bytes(b"x" * 1000)
    cli = [sys.executable, "-m", "arcbench.cli", "--store", str(store.root), "store", "verify"]
    assert subprocess.run(cli, capture_output=True).returncode == 0
    _flip_byte(store.object_path(sha))
    proc = subprocess.run(cli, capture_output=True, text=True)
    assert proc.returncode == 1
    assert sha in proc.stderr


def test_gc_keeps_lineage_of_current_results_and_removes_the_rest(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    store = Store(tmp_path / "store")
    Path("results").mkdir()
    Path("config.txt").write_text("source\n")
    first = Job("make_a", {}, ["config.txt"], ["results/a.txt"], {"code": "c1"}, 1, store)
    first.write_bytes("results/a.txt", b"A")
    first.finish()
    second = Job("make_b", {}, ["results/a.txt"], ["results/b.txt"], {"code": "c2"}, 1, store)
    second.write_bytes("results/b.txt", b"B")
    second.finish()
    orphan = store.put_bytes(b"not referenced by anything")
    # a.txt is superseded: its old bytes stay in b's lineage, so they are kept.
    again = Job("make_a", {}, ["config.txt"], ["results/a.txt"], {"code": "c1"}, 1, store)
    again.write_bytes("results/a.txt", b"A2")
    again.finish()
    before = set(store.iter_objects())
    assert gc(store, [Path("results")], dry_run=True) == [orphan]
    assert set(store.iter_objects()) == before  # dry run removes nothing
    assert gc(store, [Path("results")], dry_run=False) == [orphan]
    assert store.has(hashlib.sha256(b"A").hexdigest())
    # Remove b: its record and the old A bytes leave the lineage of the current results.
    Path("results/b.txt").unlink()
    removed = set(gc(store, [Path("results")], dry_run=False))
    assert hashlib.sha256(b"B").hexdigest() in removed
    assert hashlib.sha256(b"A").hexdigest() in removed
    assert store.has(hashlib.sha256(b"A2").hexdigest())
    assert store.verify().ok


def _put_from_fifo(root: str, fifo: str) -> None:
    Store(root).put_file(fifo)


def test_killed_put_leaves_no_object(tmp_path: Path) -> None:
    """A writer killed half-way leaves debris in tmp/ only; gc clears it, verify stays clean."""
    store = Store(tmp_path / "store")
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    child = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "from arcbench.infra.store import Store; "
            f"Store({str(store.root)!r}).put_stream(open({str(fifo)!r}, 'rb'))",
        ]
    )
    with open(fifo, "wb") as pipe:
        pipe.write(b"x" * (3 << 20))  # more than one chunk: the child is mid-copy
        pipe.flush()
        deadline = time.monotonic() + 30
        while not any((store.root / "tmp").glob("put-*")) and time.monotonic() < deadline:
            time.sleep(0.01)
        child.send_signal(signal.SIGKILL)
        child.wait()
    assert child.returncode == -signal.SIGKILL
    assert list(store.iter_objects()) == []
    assert any((store.root / "tmp").iterdir())
    assert store.verify().ok
    store.sweep(set, dry_run=False)
    assert not (store.root / "tmp").exists()


def _put_many(root: str, payloads: list[bytes]) -> list[str]:
    store = Store(root)
    return [store.put_bytes(p) for p in payloads]


def test_concurrent_puts_of_same_and_different_objects(tmp_path: Path) -> None:
    root = str(tmp_path / "store")
    shared = [os.urandom(1 << 20) for _ in range(3)]
    jobs = [shared + [os.urandom(200_000) for _ in range(3)] for _ in range(6)]
    with mp.get_context("spawn").Pool(6) as pool:
        results = pool.starmap(_put_many, [(root, payloads) for payloads in jobs])
    expected = {hashlib.sha256(p).hexdigest() for payloads in jobs for p in payloads}
    assert {sha for shas in results for sha in shas} == expected
    store = Store(root)
    assert set(store.iter_objects()) == expected
    report = store.verify()
    assert report.ok and report.checked == len(expected)


def _flip_byte(path: Path) -> None:
    os.chmod(path, 0o644)
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    path.write_bytes(bytes(data))
