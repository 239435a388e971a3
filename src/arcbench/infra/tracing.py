"""The files a job really opens, recorded at the OS level for the leakage audit.

A Python-level hook would miss reads made from C++ (pyarrow opens parquet files itself) and
reads through other names for the same bytes (a store object instead of the results path). So a
traced job re-executes itself under `strace -f` (all threads and children), which logs every
successful `open`/`openat` with the kernel's resolved path of the new descriptor (`-y`). When
the job body ends, the job opens a marker path; the opens before it are the body's (the record
keeping that follows hashes the declared inputs and is not the scorer's doing). Each path is
then resolved to an artifact: a file under `results/` or `resources/` by its path, a store
object through the store's output index to the results path it was written as, and given a
role (`arcbench.layout`).

Cost: the traced opens are cheap (`--seccomp-bpf` stops only on them), but ptrace makes thread
pools that synchronise through futexes much slower (torch scoring on 2 threads: 14 instead of
115 candidates/s; on 1 thread: 78, untraced or not). Traced jobs should run single-threaded
(`threads.score: 1` in config.yaml); `arcbench.infra.job.job` says so in the log otherwise.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from arcbench.infra.errors import ArcbenchError
from arcbench.infra.store import Store, sha256_file
from arcbench.layout import role_of

TRACE_ENV = "ARCBENCH_TRACE"
MARKER = "/arcbench-trace-marker/end-of-job-body"
SYSCALLS = "trace=open,openat,openat2"
# `<pid> openat(AT_FDCWD</cwd>, "rel", O_RDONLY) = 3</abs/path>`, or its `<... resumed>` tail.
_OPENED = re.compile(r"\b(?:open|openat|openat2)\b.*=\s+\d+<(?P<path>[^>]*)>\s*$")
_WAIT_S = 30.0

Producers = Callable[[str], list[tuple[str, dict[str, Any]]]]


class TracingUnavailable(ArcbenchError):
    """strace is missing or cannot trace here; a traced job cannot run without it."""


def active() -> Path | None:
    """The trace file of this process, when it runs under strace for a job."""
    value = os.environ.get(TRACE_ENV)
    return Path(value) if value else None


def ensure_traced() -> None:
    """Re-execute this process (same pid, same arguments) under strace, unless it already is.

    Called before the job does anything observable, so the traced process runs the whole job.
    """
    if active() is not None:
        return
    strace = shutil.which("strace")
    if strace is None:
        raise TracingUnavailable(
            "this job records the files it opens for the leakage audit and needs strace "
            "(Debian/Ubuntu: apt-get install strace); it was not found on PATH"
        )
    fd, trace = tempfile.mkstemp(prefix="arcbench-", suffix=".strace")
    os.close(fd)
    sys.stdout.flush()
    sys.stderr.flush()
    # --seccomp-bpf: only the traced calls stop the process, so torch's thread traffic runs free.
    argv = [strace, "-f", "-qq", "-y", "--seccomp-bpf", "-e", SYSCALLS, "-o", trace, "--"]
    os.execve(strace, [*argv, sys.executable, *sys.orig_argv[1:]], {**os.environ, TRACE_ENV: trace})


def mark_end() -> None:
    """Open the marker path (it does not exist): the trace shows where the job body ended."""
    with contextlib.suppress(OSError):
        os.close(os.open(MARKER, os.O_RDONLY))


def read_opens(trace: Path) -> list[str]:
    """Resolved paths opened for reading before the marker, in first-open order, deduplicated."""
    deadline = time.monotonic() + _WAIT_S
    while True:  # strace writes the marker line soon after the call; wait until it is there
        lines = trace.read_text(errors="replace").splitlines()
        end = next((i for i, line in enumerate(lines) if MARKER in line), None)
        if end is not None:
            break
        if time.monotonic() > deadline:
            raise TracingUnavailable(f"{trace}: the end-of-job marker never reached the trace")
        time.sleep(0.05)
    seen: dict[str, None] = {}
    for line in lines[:end]:
        match = _OPENED.search(line)
        if match is None or "O_WRONLY" in line or "O_DIRECTORY" in line:
            continue
        path = match.group("path")
        if not path.endswith(" (deleted)"):
            seen.setdefault(path, None)
    return list(seen)


def resolve(
    paths: Iterable[str],
    workdir: Path,
    store: Store,
    producers: Producers,
    own: Iterable[str] = (),
) -> list[dict[str, Any]]:
    """The opened workflow artifacts: results/resources files and store objects, each with its
    hash, the results path it stands for and that path's role. Library files, sources and the
    job's own outputs (read back when they are stored; `own` holds their paths and hashes) are
    not artifacts and are left out."""
    workdir, objects = workdir.resolve(), (store.root / "objects").resolve()
    own = set(own)
    entries: list[dict[str, Any]] = []
    for raw in paths:
        path = Path(raw)
        if path.is_dir():
            continue  # a directory opened to fsync it or list it, not a read of bytes
        if path.is_relative_to(objects):
            sha, via = path.name, "store"
            if sha in own:
                continue
            artifact = next(
                (o["path"] for _, r in producers(sha) for o in r["outputs"] if o["sha256"] == sha),
                None,
            )
            shown = str(path)
        elif path.is_relative_to(workdir) and path.relative_to(workdir).parts[0] in (
            "results",
            "resources",
        ):
            shown = artifact = str(path.relative_to(workdir))
            if artifact in own or not path.is_file():
                continue
            sha, via = sha256_file(path), "workdir"
        else:
            continue
        role = role_of(artifact) if artifact else None
        entries.append(
            {
                "path": shown,
                "via": via,
                "sha256": sha,
                "artifact": artifact,
                **(role.as_dict() if role else {"role": "unknown", "env": None, "split": None}),
            }
        )
    return entries
