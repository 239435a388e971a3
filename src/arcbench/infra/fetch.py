"""Verified checkpoint download: streamed, retried with back-off, resumed, SHA-256 checked.

The bytes are streamed into `partial/` inside the store (the same filesystem as the objects, so
the verified file is renamed into place rather than copied). A partial file survives a failed
attempt, and the next attempt asks the server for the remaining bytes with an HTTP `Range`
header; a server that ignores ranges sends the whole body again and the partial file is
restarted. Only after the SHA-256 matches does the file become a store object; on a mismatch the
partial file is deleted and nothing is stored.
"""

from __future__ import annotations

import hashlib
import http.client
import os
import time
import urllib.error
import urllib.parse
import urllib.request
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from arcbench.infra.errors import ChecksumMismatch, FetchError, UnpinnedChecksum
from arcbench.infra.store import CHUNK, Store, sha256_file

ProgressFn = Callable[[int, int | None], None]


@dataclass(frozen=True)
class CheckpointEntry:
    """One entry of `checkpoints:` in config."""

    name: str
    url: str
    sha256: str | None
    size: int | None = None

    @classmethod
    def from_config(cls, name: str, entry: dict) -> CheckpointEntry:
        return cls(name=name, url=entry["url"], sha256=entry.get("sha256"), size=entry.get("size"))


@dataclass(frozen=True)
class FetchResult:
    sha256: str
    size: int
    pinned: bool


def fetch(
    entry: CheckpointEntry,
    store: Store,
    *,
    allow_unpinned: bool = False,
    retries: int = 4,
    backoff: float = 0.5,
    timeout: float = 10.0,
    progress: ProgressFn | None = None,
) -> FetchResult:
    """Download `entry` into the store and return its hash (see the module docstring).

    Raises `UnpinnedChecksum` before any network access when the entry has no hash and
    `allow_unpinned` is false; `ChecksumMismatch` when the bytes are not the pinned ones;
    `FetchError` when every attempt failed (the total wait is bounded by
    `retries * timeout + backoff * (2**retries - 1)`).
    """
    if entry.sha256 is None and not allow_unpinned:
        raise UnpinnedChecksum(
            f"checkpoint '{entry.name}' ({entry.url}) has no pinned sha256 in config key "
            f"checkpoints.{entry.name}.sha256; pin it, or set allow_unpinned: true to record the computed hash"
        )
    scheme = urllib.parse.urlparse(entry.url).scheme
    if scheme not in ("http", "https", "file"):
        raise FetchError(
            f"checkpoint '{entry.name}': unsupported URL scheme '{scheme}' in {entry.url} (expected https, http or file)"
        )
    partial_dir = store.root / "partial"
    partial_dir.mkdir(parents=True, exist_ok=True)
    partial = partial_dir / (hashlib.sha256(entry.url.encode()).hexdigest()[:32] + ".part")

    _download_with_retries(entry, partial, retries, backoff, timeout, progress)

    size = partial.stat().st_size
    actual = sha256_file(partial)
    if entry.size is not None and size != entry.size:
        partial.unlink()
        raise FetchError(
            f"checkpoint '{entry.name}': {entry.url}: expected size {entry.size} bytes, got {size}; nothing was stored"
        )
    if entry.sha256 is not None and actual != entry.sha256.lower():
        partial.unlink()
        raise ChecksumMismatch(f"checkpoint '{entry.name}' ({entry.url})", entry.sha256, actual)
    store.adopt(partial, actual)
    return FetchResult(sha256=actual, size=size, pinned=entry.sha256 is not None)


def _download_with_retries(
    entry: CheckpointEntry,
    partial: Path,
    retries: int,
    backoff: float,
    timeout: float,
    progress: ProgressFn | None,
) -> None:
    """Attempt the download up to `retries + 1` times with exponential back-off; a client
    error (4xx other than 408/429) will not go away by retrying, so it stops at once."""
    error: Exception | None = None
    for attempt in range(retries + 1):
        if attempt:
            time.sleep(backoff * 2 ** (attempt - 1))
        try:
            _download(entry.url, partial, timeout, progress)
            error = None
            break
        except (OSError, http.client.HTTPException) as err:
            error = err
            if (
                isinstance(err, urllib.error.HTTPError)
                and 400 <= err.code < 500
                and err.code not in (408, 429)
            ):
                partial.unlink(missing_ok=True)
                break  # a client error will not go away by retrying
    if error is not None:
        # The partial file is kept after transient failures: the next run resumes from it.
        raise FetchError(
            f"checkpoint '{entry.name}': {entry.url} failed after {attempt + 1} attempt(s): {error}"
        )


def _download(url: str, partial: Path, timeout: float, progress: ProgressFn | None) -> None:
    """One attempt: continue `partial` from its current length, or restart it."""
    have = partial.stat().st_size if partial.exists() else 0
    if urllib.parse.urlparse(url).scheme == "file":
        source = Path(urllib.request.url2pathname(urllib.parse.urlparse(url).path))
        total = source.stat().st_size  # FileNotFoundError is an OSError: retried, then reported
        with open(source, "rb") as src, open(partial, "ab" if have <= total else "wb") as out:
            src.seek(have if have <= total else 0)
            _copy(src, out, total, progress)
        return
    request = urllib.request.Request(url, headers={"Range": f"bytes={have}-"} if have else {})
    try:
        response = urllib.request.urlopen(request, timeout=timeout)
    except urllib.error.HTTPError as err:
        if err.code == 416 and have:  # we already hold every byte
            return
        raise
    with response:
        resumed = response.status == 206
        length = response.headers.get("Content-Length")
        total = (int(length) + (have if resumed else 0)) if length is not None else None
        with open(partial, "ab" if resumed else "wb") as out:
            written = _copy(response, out, total, progress)
        expected = int(length) if length is not None else None
        if expected is not None and written < expected:
            raise http.client.IncompleteRead(b"", expected - written)


def _copy(src, out, total: int | None, progress: ProgressFn | None) -> int:
    written = 0
    while chunk := src.read(CHUNK):
        out.write(chunk)
        written += len(chunk)
        if progress is not None:
            progress(out.tell(), total)
    out.flush()
    os.fsync(out.fileno())
    return written
