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
import importlib.util
import os
import re
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from arcbench.infra import strace_text
from arcbench.infra.errors import ArcbenchError
from arcbench.infra.store import Store, sha256_file
from arcbench.layout import role_of

TRACE_ENV = "ARCBENCH_TRACE"
# In a job that a traced job server forked (arcbench.infra.jobserver): `<pid>:<offset>`, the
# job's process and where the server's trace stood before the fork.
TRACE_ROOT_ENV = "ARCBENCH_TRACE_ROOT"
MARKER = "/arcbench-trace-marker/end-of-job-body"
SYSCALLS = "trace=open,openat,openat2"
# A traced job server's trace also records every new process and thread, so that each job's
# part of the one trace is the lines of its own process tree.
SERVER_SYSCALLS = SYSCALLS + ",clone,clone3,fork,vfork"
# `<pid> openat(AT_FDCWD</cwd>, "rel", O_RDONLY) = 3</abs/path>`, or its `<... resumed>` tail.
_OPENED = re.compile(r"\b(?:open|openat|openat2)\b.*=\s+\d+<(?P<path>[^>]*)>\s*$")
_WAIT_S = 30.0

Producers = Callable[[str], list[tuple[str, dict[str, Any]]]]


class TracingUnavailable(ArcbenchError):
    """strace is missing or cannot trace here; a traced job cannot run without it."""


@dataclass(frozen=True)
class Trace:
    """Where a traced job's opens are: its own trace file, or - for a job that a traced job
    server forked - the server's, of which the job's part is the lines of its process tree
    (`root`, its threads and children) after `offset`."""

    path: Path
    root: int | None = None
    offset: int = 0

    @property
    def shared(self) -> bool:
        """Whether the file is a job server's (it outlives the job), not the job's own."""
        return self.root is not None


def active() -> Trace | None:
    """The trace of this process, when it runs under strace for a job."""
    value = os.environ.get(TRACE_ENV)
    if not value:
        return None
    root = os.environ.get(TRACE_ROOT_ENV)
    if root is None:
        return Trace(Path(value))
    pid, offset = root.split(":")
    return Trace(Path(value), int(pid), int(offset))


def strace_command(
    prefix: str, syscalls: str = SYSCALLS, stoppable: bool = False
) -> tuple[list[str], Path]:
    """The strace command line before the traced program, and the new (empty) temporary file
    it writes the trace to, named `prefix`*.strace; the file is made only once strace is
    known to be there, so a missing strace leaves nothing behind. Every process and thread
    (`-f`), the resolved path of each new descriptor (`-y`). --seccomp-bpf: only the traced
    calls stop the process, so torch's thread traffic runs free. `stoppable`: strace ends on
    SIGTERM (`-I1`; by default it blocks it while it runs a program), detaching what it traces
    - a job server's stop. A job still running then never finds its end marker in the trace,
    so it fails rather than pass half-traced."""
    strace = shutil.which("strace")
    if strace is None:
        raise TracingUnavailable(
            "this job records the files it opens for the leakage audit and needs strace "
            "(Debian/Ubuntu: apt-get install strace); it was not found on PATH"
        )
    fd, trace = tempfile.mkstemp(prefix=prefix, suffix=".strace")
    os.close(fd)
    stop = ["-I1"] if stoppable else []
    return [
        strace,
        "-f",
        "-qq",
        "-y",
        *stop,
        "--seccomp-bpf",
        "-e",
        syscalls,
        "-o",
        trace,
        "--",
    ], Path(trace)


def ensure_traced() -> None:
    """Re-execute this process (same pid, same arguments) under strace, unless it already is.

    Called before the job does anything observable, so the traced process runs the whole job.
    """
    if active() is not None:
        return
    argv, trace = strace_command("arcbench-")
    sys.stdout.flush()
    sys.stderr.flush()
    os.execve(
        argv[0], [*argv, sys.executable, *sys.orig_argv[1:]], {**os.environ, TRACE_ENV: str(trace)}
    )


def mark_end() -> None:
    """Open the marker path (it does not exist): the trace shows where the job body ended."""
    with contextlib.suppress(OSError):
        os.close(os.open(MARKER, os.O_RDONLY))


def read_opens(trace: Path, root: int | None = None, offset: int = 0) -> list[str]:
    """Resolved paths opened for reading before the marker, in first-open order, deduplicated:
    all of the file's, or with `root`, those of that process's tree after byte `offset`."""
    deadline = time.monotonic() + _WAIT_S
    while True:  # strace writes the marker line soon after the call; wait until it is there
        with open(trace, "rb") as handle:
            handle.seek(max(offset - 1, 0))
            text = handle.read()
        if offset > 0:  # from the first whole line: `offset` may fall inside one
            text = text[text.find(b"\n") + 1 :]
        lines = strace_text.joined(text.decode(errors="replace").splitlines())
        if root is not None:
            lines = strace_text.tree_lines(lines, root)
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
        if "O_CREAT" in line and "O_EXCL" in line:
            continue  # created by this very open (a temp file): it cannot hold anyone's bytes
        path = match.group("path")
        if not path.endswith(" (deleted)"):
            seen.setdefault(module_source(path), None)
    return list(seen)


def module_source(path: str) -> str:
    """The source file a bytecode cache file stands for (`pkg/__pycache__/m.cpython-311.pyc` ->
    `pkg/m.py`, where that source exists), else the path itself. Whether the interpreter read a
    module from its source, its `.pyc` or both (a stale cache) depends on what earlier runs left
    behind, not on the job; naming the module by its source keeps the trace, and so the record
    and the leakage audit, the same bytes either way."""
    if not path.endswith(".pyc") or "__pycache__" not in path:
        return path
    try:
        source = importlib.util.source_from_cache(path)
    except ValueError:  # not a PEP 3147 cache name
        return path
    return source if os.path.isfile(source) else path


# Where files a job may open without naming them in its policy live: the interpreter and its
# packages (the venv may sit inside the checkout, so these are checked first), the OS, the code.
_SYSTEM_DIRS = ("/usr", "/lib", "/lib64", "/bin", "/sbin", "/etc", "/proc", "/sys", "/dev", "/run")
_CACHE = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
ALWAYS_ALLOWED = frozenset({"system", "code", "store-internal", "external"})


@dataclass(frozen=True)
class Places:
    """The folders a trace is read against: the job's working directory, the store, the temp
    dir and the code (the package and the workflow). Anything a job opens inside the working
    directory, the store or the temp dir must be a known artifact or a known place. `resumed`:
    the job's own folders of resumed work (infra.resume): its earlier run's units, computed
    from the same inputs by the same code, are not a read of anyone else's bytes."""

    workdir: Path
    store: Store
    code: tuple[Path, ...] = ()
    resumed: tuple[Path, ...] = ()
    temp: Path = field(default_factory=lambda: Path(tempfile.gettempdir()).resolve())
    system: tuple[Path, ...] = field(default_factory=lambda: _system_dirs())


def _system_dirs() -> tuple[Path, ...]:
    """The interpreter's prefixes and site dirs, the OS folders and the renderers' caches,
    resolved once per trace (every opened file is checked against them)."""
    prefixes = {sys.prefix, sys.base_prefix, sys.exec_prefix, *map(str, _site_dirs())}
    caches = [Path(os.environ.get("MESA_SHADER_CACHE_DIR", _CACHE / "mesa_shader_cache"))]
    caches.append(_CACHE / "fontconfig")  # the renderers' and fonts' own caches
    return (
        tuple(Path(p).resolve() for p in sorted(prefixes))
        + tuple(map(Path, _SYSTEM_DIRS))
        + tuple(c.resolve() for c in caches)
    )


def _site_dirs() -> list[str]:
    import site

    return [*site.getsitepackages(), site.getusersitepackages()]


def _under(path: Path, roots: Iterable[Path]) -> bool:
    return any(path == root or path.is_relative_to(root) for root in roots)


def _own_temp(path: Path, own: set[str], workdir: Path) -> bool:
    """An atomic writer's temp file of one of the job's outputs (`.<name>.<random>.tmp`)."""
    name = path.name
    if not (name.startswith(".") and name.endswith(".tmp")) or not path.is_relative_to(workdir):
        return False
    folder = path.parent.relative_to(workdir)
    return any(Path(o).parent == folder and name.startswith(f".{Path(o).name}.") for o in own)


def _place(path: Path, places: Places, own: set[str]) -> str | None:
    """The class of a file that is not a results/resources artifact or a store object, or None
    for what is not the job's read at all (its own outputs' temp files)."""
    store_root = places.store.root.resolve()
    if _under(path, places.system):
        return "system"
    if _under(path, places.resumed):
        return None  # the job's own resumed units: left out like its outputs' temp files
    if path.is_relative_to(store_root):
        rel = path.relative_to(store_root).parts
        if rel[:1] == ("evaluations",):
            return "registry"  # the probe's once-per-selection registry of test evaluations
        return "store-internal" if rel[:1] in (("lock",), ("tmp",)) else "store-other"
    if _own_temp(path, own, places.workdir):
        return None
    if _under(path, places.code) or _under(path, [places.workdir / ".snakemake"]):
        return "code"
    if path.is_relative_to(places.workdir):
        return "unlisted"  # in the working directory, outside the results layout
    if path.is_relative_to(places.temp):
        return "temp"
    return "external"


def resolve(
    paths: Iterable[str],
    places: Places,
    producers: Producers,
    own: Iterable[str] = (),
) -> list[dict[str, Any]]:
    """Every file the job opened for reading, classified: results/resources files and store
    objects as artifacts (hash, the results path they stand for, its role), every other file by
    where it is (`system`, `code`, `store-internal`, `registry`, `temp`, `unlisted`,
    `store-other`, `external`), with the hash of anything that is not system or code (so the
    audit can recognise copied bytes). The job's own outputs (read back when they are stored;
    `own` holds their paths and hashes) are left out, as are directories."""
    workdir, objects = places.workdir.resolve(), (places.store.root / "objects").resolve()
    places = replace(
        places,
        workdir=workdir,
        code=tuple(p.resolve() for p in places.code),
        resumed=tuple(p.resolve() for p in places.resumed),
    )
    own = set(own)
    entries: list[dict[str, Any]] = []
    for raw in paths:
        path = Path(raw)
        if path.is_dir():
            continue  # a directory opened to fsync it or list it, not a read of bytes
        if path.is_relative_to(objects):
            entry = _store_object(path, own, producers)
        elif path.is_relative_to(workdir) and path.relative_to(workdir).parts[0] in (
            "results",
            "resources",
        ):
            entry = _workdir_artifact(path, workdir, own)
        else:
            place = _place(path, places, own)
            if place is None:
                continue
            entry = {
                "path": _shown(path, place, workdir, places.store.root.resolve()),
                "via": place,
                "sha256": None if place in ("system", "code") else _hash(path),
                "artifact": None,
                "role": place,
                "env": None,
                "split": None,
            }
        if entry is not None:
            entries.append(entry)
    return entries


def _shown(path: Path, place: str, workdir: Path, store_root: Path) -> str:
    """How a classified file is named in the record: relative to the store (`store:...`) or to
    the working directory where it lies in one, so that records and audits read the same in
    every clone."""
    if path.is_relative_to(store_root):
        return "store:" + path.relative_to(store_root).as_posix()
    if place == "unlisted":
        return path.relative_to(workdir).as_posix()
    return str(path)


def _hash(path: Path) -> str | None:
    try:
        return sha256_file(path) if path.is_file() else None
    except OSError:
        return None


def _store_object(path: Path, own: set[str], producers: Producers) -> dict[str, Any] | None:
    sha = path.name
    if sha in own:
        return None
    artifact = next(
        (o["path"] for _, r in producers(sha) for o in r["outputs"] if o["sha256"] == sha), None
    )
    role = role_of(artifact) if artifact else None
    return {
        "path": str(path),
        "via": "store",
        "sha256": sha,
        "artifact": artifact,
        **(role.as_dict() if role else {"role": "unknown", "env": None, "split": None}),
    }


def _workdir_artifact(path: Path, workdir: Path, own: set[str]) -> dict[str, Any] | None:
    artifact = str(path.relative_to(workdir))
    if artifact in own or not path.is_file():
        return None
    return {
        "path": artifact,
        "via": "workdir",
        "sha256": sha256_file(path),
        "artifact": artifact,
        **role_of(artifact).as_dict(),
    }
