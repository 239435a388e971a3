"""Content-addressed artifact store: every artifact kept once, by the SHA-256 of its bytes.

Layout under the root (default `.arcbench/store`, `ARCBENCH_STORE` overrides):

    objects/sha256/ab/<hex>   read-only objects (0444)
    tmp/                      in-flight writes, on the same filesystem so `os.replace` is atomic
    quarantine/               objects that failed `verify`, moved aside and never deleted
    resume/<job identity>/    units a stopped long job finished, for its rerun (infra.resume);
                              removed when that job succeeds, never by `gc`
    lock                      flock: shared while putting, exclusive while sweeping

Writers need no coordination beyond the shared lock: an object's name is its content, so two
processes committing the same bytes race harmlessly, and a process killed mid-write leaves only a
file in `tmp/`, never a partial object.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import io
import os
import shutil
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO

from arcbench.infra.atomicio import atomic_writer
from arcbench.infra.errors import CorruptObject

CHUNK = 1 << 20
DEFAULT_ROOT = ".arcbench/store"
ENV_VAR = "ARCBENCH_STORE"


def sha256_file(path: str | os.PathLike[str]) -> str:
    """Hex SHA-256 of a file, streamed so large checkpoints do not need to fit in memory."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        while chunk := handle.read(CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


def resolve_root(configured: str | os.PathLike[str] | None = None) -> Path:
    """The store root: `ARCBENCH_STORE` if set, else the configured path, else the default."""
    return Path(os.environ.get(ENV_VAR) or configured or DEFAULT_ROOT)


@dataclass(frozen=True)
class VerifyReport:
    """Outcome of re-hashing every object."""

    checked: int
    corrupt: list[tuple[str, str, Path]] = field(default_factory=list)  # (name, actual, moved to)

    @property
    def ok(self) -> bool:
        return not self.corrupt


class Store:
    """A directory of immutable objects named by SHA-256."""

    def __init__(self, root: str | os.PathLike[str]) -> None:
        self.root = Path(root)

    # -- layout -------------------------------------------------------------------------------
    def object_path(self, sha: str) -> Path:
        """Where the object named `sha` lives (it may not exist)."""
        if len(sha) != 64 or any(c not in "0123456789abcdef" for c in sha):
            raise ValueError(f"not a sha256 hex digest: {sha!r}")
        return self.root / "objects" / "sha256" / sha[:2] / sha

    def has(self, sha: str) -> bool:
        return self.object_path(sha).is_file()

    def iter_objects(self) -> Iterator[str]:
        """Names of every stored object, in sorted order."""
        base = self.root / "objects" / "sha256"
        if not base.is_dir():
            return
        for shard in sorted(base.iterdir()):
            for obj in sorted(shard.iterdir()):
                yield obj.name

    # -- locking ------------------------------------------------------------------------------
    @contextlib.contextmanager
    def _lock(self, exclusive: bool) -> Iterator[None]:
        self.root.mkdir(parents=True, exist_ok=True)
        with open(self.root / "lock", "a+") as handle:
            fcntl.flock(handle, fcntl.LOCK_EX if exclusive else fcntl.LOCK_SH)
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)

    def exclusive(self) -> contextlib.AbstractContextManager[None]:
        """Hold the store alone: no put can start or be half-way while this is held."""
        return self._lock(exclusive=True)

    def shared(self) -> contextlib.AbstractContextManager[None]:
        """Hold the store beside other users; a running job holds this so that `gc` (which
        needs `exclusive`) cannot collect the objects it is writing."""
        return self._lock(exclusive=False)

    # -- writing ------------------------------------------------------------------------------
    def put_stream(self, source: BinaryIO) -> str:
        """Copy a byte stream into the store and return its SHA-256.

        The bytes go to `tmp/`, are fsynced, made read-only and renamed into place; if the
        object already exists the copy is dropped, so identical bytes are stored once.
        """
        with self._lock(exclusive=False):
            return self._write(source)

    def _write(self, source: BinaryIO, known: tuple[str, os.stat_result] | None = None) -> str:
        """Copy `source` to `tmp/`, fsync it and commit it under its SHA-256: hashed while it
        is copied, or `known` (the hash of a file and its stat when it was hashed), trusted
        only while the file's inode, size and modification time are still those."""
        tmp_dir = self.root / "tmp"
        tmp_dir.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=tmp_dir, prefix="put-")
        try:
            digest = hashlib.sha256() if known is None else None
            with os.fdopen(fd, "wb") as out:
                while chunk := source.read(CHUNK):
                    if digest is not None:
                        digest.update(chunk)
                    out.write(chunk)
                out.flush()
                os.fsync(out.fileno())
            if digest is not None:
                return self._commit(tmp, digest.hexdigest())
            sha, before = known  # type: ignore[misc]
            if _identity(os.fstat(source.fileno())) != _identity(before):
                source.seek(0)  # changed since it was hashed: store what it holds now
                return self._write(source)
            return self._commit(tmp, sha)
        finally:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)

    def put_file(self, path: str | os.PathLike[str]) -> str:
        """Store the bytes of a file (the file itself is left untouched).

        A file is hashed first: rebuilding an unchanged artifact re-puts bytes the store already
        holds, and writing and fsyncing them again would cost as much as the first put. The
        held copy is compared byte for byte instead (a compare is far cheaper than a second
        hash, and equal bytes under the file's hash are a verified object); one that differs is
        corrupt, so it is quarantined like `verify` does and the file's bytes are written anew.
        A new object is copied without hashing again; that the file did not change between the
        hash and the copy is checked on its inode, size and modification time, and a file that
        did is stored by hashing while it is copied.
        """
        with self._lock(exclusive=False):
            before = os.stat(path)
            sha = sha256_file(path)
            held = self.object_path(sha)
            if held.is_file():
                if _same_bytes(path, held):
                    return sha
                with contextlib.suppress(FileNotFoundError):  # a concurrent put moved it first
                    self._quarantine(sha)
            with open(path, "rb") as handle:
                return self._write(handle, known=(sha, before))

    def put_bytes(self, data: bytes) -> str:
        """Store an in-memory byte string."""
        return self.put_stream(io.BytesIO(data))

    def adopt(self, tmp_path: str | os.PathLike[str], sha: str) -> str:
        """Move an already hashed file that lives on the store's filesystem into place.

        Used by the downloader, which hashes while it streams, to avoid copying a large
        checkpoint a second time. The hash is checked again before the rename.
        """
        with self._lock(exclusive=False):
            actual = sha256_file(tmp_path)
            if actual != sha:
                raise CorruptObject(f"{tmp_path}: expected sha256 {sha}, file hashes to {actual}")
            return self._commit(str(tmp_path), sha)

    def _commit(self, tmp: str, sha: str) -> str:
        dest = self.object_path(sha)
        if dest.is_file():
            return sha
        dest.parent.mkdir(parents=True, exist_ok=True)
        os.chmod(tmp, 0o444)
        os.replace(tmp, dest)
        _fsync_dir(dest.parent)
        return sha

    # -- reading ------------------------------------------------------------------------------
    def read_bytes(self, sha: str, verify: bool = True) -> bytes:
        """The object's bytes; with `verify`, a mismatch raises `CorruptObject`."""
        path = self.object_path(sha)
        data = path.read_bytes()
        if verify:
            actual = hashlib.sha256(data).hexdigest()
            if actual != sha:
                raise CorruptObject(
                    f"store object {path}: expected sha256 {sha}, bytes hash to {actual}"
                )
        return data

    def materialize(self, sha: str, dest: str | os.PathLike[str]) -> None:
        """Copy an object to an ordinary, writable file (atomically) and check the copy's hash."""
        with open(self.object_path(sha), "rb") as src, atomic_writer(dest) as out:
            digest = hashlib.sha256()
            while chunk := src.read(CHUNK):
                digest.update(chunk)
                out.write(chunk)
            if digest.hexdigest() != sha:
                raise CorruptObject(
                    f"store object {sha} hashes to {digest.hexdigest()}; {dest} not written"
                )

    # -- maintenance --------------------------------------------------------------------------
    def verify(self) -> VerifyReport:
        """Re-hash every object; move corrupt ones to `quarantine/` (never delete them)."""
        corrupt: list[tuple[str, str, Path]] = []
        checked = 0
        with self.exclusive():
            for name in list(self.iter_objects()):
                checked += 1
                path = self.object_path(name)
                actual = sha256_file(path)
                if actual != name:
                    corrupt.append((name, actual, self._quarantine(name)))
        return VerifyReport(checked=checked, corrupt=corrupt)

    def _quarantine(self, name: str) -> Path:
        """Move a corrupt object aside (it is never deleted) and return where it went."""
        qdir = self.root / "quarantine"
        qdir.mkdir(parents=True, exist_ok=True)
        moved = qdir / f"{name}.{time.strftime('%Y%m%dT%H%M%S')}.{os.getpid()}"
        os.replace(self.object_path(name), moved)
        return moved

    def sweep(self, live: Callable[[], set[str]], dry_run: bool = True) -> list[str]:
        """Remove every object not in `live()` (and stale `tmp/` files); return what was (or would be) removed.

        The live set is computed and the sweep done under one exclusive lock, so no put is in
        flight, no object can become live in between, and every `tmp/` file is debris from a
        killed writer.
        """
        with self.exclusive():
            keep = live()
            doomed = [name for name in self.iter_objects() if name not in keep]
            if not dry_run:
                for name in doomed:
                    path = self.object_path(name)
                    os.chmod(path, 0o644)
                    path.unlink()
                shutil.rmtree(self.root / "tmp", ignore_errors=True)
            return doomed


def _identity(st: os.stat_result) -> tuple[int, int, int, int]:
    """What changes when a file's bytes are rewritten: its inode, size and mtime."""
    return (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)


def _same_bytes(a: str | os.PathLike[str], b: Path) -> bool:
    """Whether two files hold the same bytes (sizes first, then chunk by chunk)."""
    if os.path.getsize(a) != b.stat().st_size:
        return False
    with open(a, "rb") as left, open(b, "rb") as right:
        while chunk := left.read(CHUNK):
            if chunk != right.read(CHUNK):
                return False
    return True


def _fsync_dir(path: Path) -> None:
    """Persist a rename: the directory entry, not only the file, must reach the disk."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
