"""Verified downloads from a local HTTP server on 127.0.0.1 and from file:// URLs."""

from __future__ import annotations

import hashlib
import socket
import time
from pathlib import Path

import pytest
from conftest import LocalServer, Served

from arcbench.infra.errors import ChecksumMismatch, FetchError, UnpinnedChecksum
from arcbench.infra.fetch import CheckpointEntry, fetch
from arcbench.infra.store import Store

DATA = bytes(range(256)) * 4096  # 1 MiB


def _entry(url: str, data: bytes = DATA, **kw: object) -> CheckpointEntry:
    return CheckpointEntry(
        name="ck", url=url, sha256=kw.pop("sha256", hashlib.sha256(data).hexdigest()), **kw
    )


def test_good_download_enters_the_store(tmp_path: Path, http_server: LocalServer) -> None:
    http_server.files["/ck.pth"] = Served(DATA)
    store = Store(tmp_path / "store")
    result = fetch(_entry(http_server.url("/ck.pth")), store)
    assert result.sha256 == hashlib.sha256(DATA).hexdigest() and result.pinned
    assert store.read_bytes(result.sha256) == DATA
    assert not any((store.root / "partial").iterdir())


def test_wrong_hash_stores_nothing(tmp_path: Path, http_server: LocalServer) -> None:
    http_server.files["/ck.pth"] = Served(DATA)
    store = Store(tmp_path / "store")
    wrong = "0" * 64
    with pytest.raises(ChecksumMismatch) as info:
        fetch(_entry(http_server.url("/ck.pth"), sha256=wrong), store)
    message = str(info.value)
    assert wrong in message and hashlib.sha256(DATA).hexdigest() in message
    assert list(store.iter_objects()) == []
    assert not any((store.root / "partial").iterdir())


def test_dropped_connection_is_retried_and_resumed(
    tmp_path: Path, http_server: LocalServer
) -> None:
    http_server.files["/ck.pth"] = Served(DATA, drop_after=300_000)
    store = Store(tmp_path / "store")
    result = fetch(_entry(http_server.url("/ck.pth")), store, backoff=0.01)
    assert store.read_bytes(result.sha256) == DATA
    assert http_server.requests == [("/ck.pth", None), ("/ck.pth", "bytes=300000-")]


def test_server_without_ranges_restarts_the_file(tmp_path: Path, http_server: LocalServer) -> None:
    http_server.files["/ck.pth"] = Served(DATA, drop_after=300_000, ranges=False)
    store = Store(tmp_path / "store")
    result = fetch(_entry(http_server.url("/ck.pth")), store, backoff=0.01)
    assert store.read_bytes(result.sha256) == DATA


def test_unreachable_url_fails_clearly_after_bounded_retries(tmp_path: Path) -> None:
    with socket.socket() as sock:  # a port that was free a moment ago: nothing listens there
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    url = f"http://127.0.0.1:{port}/ck.pth"
    start = time.monotonic()
    with pytest.raises(FetchError, match=r"failed after 3 attempt\(s\)") as info:
        fetch(_entry(url), Store(tmp_path / "store"), retries=2, backoff=0.01, timeout=2)
    assert url in str(info.value)
    assert time.monotonic() - start < 30  # guards against a hang, not a speed claim


def test_client_error_is_not_retried(tmp_path: Path, http_server: LocalServer) -> None:
    with pytest.raises(FetchError, match="404"):
        fetch(_entry(http_server.url("/missing.pth")), Store(tmp_path / "store"), backoff=0.01)
    assert len(http_server.requests) == 1


def test_unpinned_entry_is_refused_unless_allowed(tmp_path: Path) -> None:
    source = tmp_path / "ck.pth"
    source.write_bytes(DATA)
    store = Store(tmp_path / "store")
    entry = _entry(source.as_uri(), sha256=None)
    with pytest.raises(UnpinnedChecksum, match=r"checkpoints\.ck\.sha256"):
        fetch(entry, store)
    result = fetch(entry, store, allow_unpinned=True)
    assert result.sha256 == hashlib.sha256(DATA).hexdigest() and not result.pinned


def test_size_mismatch_is_an_error(tmp_path: Path) -> None:
    source = tmp_path / "ck.pth"
    source.write_bytes(DATA)
    with pytest.raises(FetchError, match=f"expected size 5 bytes, got {len(DATA)}"):
        fetch(_entry(source.as_uri(), size=5), Store(tmp_path / "store"))


def test_unsupported_scheme(tmp_path: Path) -> None:
    with pytest.raises(FetchError, match="unsupported URL scheme 'ftp'"):
        fetch(_entry("ftp://example.invalid/ck.pth"), Store(tmp_path / "store"))
