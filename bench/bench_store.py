"""Store put throughput against the raw limit: read + SHA-256 + write + fsync of the same bytes.

Disk throughput drifts while the page cache writes back (whatever is timed second pays for the
first), so every timing starts after `os.sync()`, the raw copy and the put alternate, and the
ratio is of medians over repeats.
"""

from __future__ import annotations

import hashlib
import os
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from arcbench.infra.store import CHUNK, Store

SIZE = 128 << 20
REPEATS = 7


def _raw_copy(src: Path, dst: Path) -> None:
    digest = hashlib.sha256()
    with open(src, "rb") as i, open(dst, "wb") as o:
        while chunk := i.read(CHUNK):
            digest.update(chunk)
            o.write(chunk)
        o.flush()
        os.fsync(o.fileno())


def _timed(fn: Callable[[], object]) -> float:
    os.sync()  # start each timing with no other write-back pending
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def run() -> list[tuple[str, str, float, float, str]]:
    mb = SIZE / (1 << 20)
    rows = []
    with tempfile.TemporaryDirectory(dir=".") as tmp:
        root = Path(tmp)
        src = root / "payload.bin"
        src.write_bytes(os.urandom(SIZE))
        dedup = Store(root / "dedup")
        dedup.put_file(src)
        cases = {
            "store put (new object)": lambda i: Store(root / f"store-{i}").put_file(src),
            "store put (already stored)": lambda i: dedup.put_file(src),
        }
        for name, put in cases.items():
            raws, ours = [], []
            for i in range(REPEATS):
                ours.append(_timed(lambda i=i, put=put: put(i)))
                raw_dest = root / f"raw-{len(rows)}-{i}.bin"
                raws.append(_timed(lambda dest=raw_dest: _raw_copy(src, dest)))
            raw_s, our_s = statistics.median(raws), statistics.median(ours)
            rows.append(
                (name, "MB/s", mb / our_s, mb / raw_s, "vs read+sha256+write+fsync, median")
            )
    return rows
