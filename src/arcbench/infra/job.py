"""One job of the workflow: atomic outputs, put into the store, and the run record that says
how they were made; `with job(snakemake)` is the whole contract a rule's script signs.

The job also captures the log (`arcbench.infra.logcapture`) and, for rules with the param
`trace: True`, runs under strace (`arcbench.infra.tracing`), keeping the files it opened.
"""

from __future__ import annotations

import contextlib
import json
import os
import platform
import resource
import sys
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO

from arcbench.infra import tracing
from arcbench.infra.atomicio import atomic_writer
from arcbench.infra.environment import (
    REPO_ROOT,
    execution_host,
    git_state,
    lock_hash,
    now,
    package_versions,
)
from arcbench.infra.errors import ArcbenchError
from arcbench.infra.jobserver import delegate, job_imported, served
from arcbench.infra.logcapture import capture_log
from arcbench.infra.records import RECORD_SCHEMA, Records
from arcbench.infra.resume import FOLDER as RESUME_FOLDER
from arcbench.infra.resume import Resume, identity
from arcbench.infra.store import Store, resolve_root, sha256_file

# the code a job may read: the arcbench package and the checkout's workflow (scripts, rules,
# schemas, data) - not the rest of the checkout, where a copied artifact could hide
CODE = (REPO_ROOT / "src", REPO_ROOT / "workflow")


@dataclass
class Job:
    """A job in progress: writes its outputs atomically into `results/`, and into the store when
    it finishes.

    Construct it directly in tests; `from_snakemake` builds it inside a rule's script.
    """

    rule: str
    wildcards: dict[str, str]
    inputs: list[str]
    outputs: list[str]
    params: dict[str, Any]
    threads: int
    store: Store
    log: str | None = None
    sources: list[dict[str, Any]] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)
    _written: dict[str, str] = field(default_factory=dict)
    _start: str = field(default_factory=now)
    _resume: Resume | None = None

    @classmethod
    def from_snakemake(cls, smk: Any) -> Job:
        """Read rule, wildcards, files, params and threads off Snakemake's `snakemake` object.

        The thread count that numerics run on is the rule's `params.threads` (the config's),
        not `smk.threads`: Snakemake scales that down under a smaller `--cores`, and float
        reductions split over fewer threads give other bytes. A rule without the param uses
        Snakemake's count (rules whose results do not depend on threads)."""
        params = {name: value for name, value in smk.params.items()}
        return cls(
            rule=smk.rule,
            wildcards={k: str(v) for k, v in smk.wildcards.items()},
            inputs=[str(p) for p in smk.input],
            outputs=[str(p) for p in smk.output],
            params=params,
            threads=int(params.get("threads", smk.threads)),
            store=Store(resolve_root(smk.config.get("store"))),
            log=str(smk.log[0]) if len(smk.log) else None,
        )

    # writing outputs
    @contextlib.contextmanager
    def writer(self, path: str | os.PathLike[str]) -> Iterator[BinaryIO]:
        """An atomic binary writer for one declared output. Its bytes go into the store when
        the job finishes, with every other output: after a traced job's end mark, so what
        the store already holds cannot change the files the body is seen to open."""
        with atomic_writer(self._declared(path)) as handle:
            yield handle

    def write_bytes(self, path: str | os.PathLike[str], data: bytes) -> None:
        with self.writer(path) as handle:
            handle.write(data)

    def write_json(self, path: str | os.PathLike[str], obj: Any) -> None:
        """One declared output as JSON: sorted keys, two-space indent, a final newline, so the
        same object always gives the same bytes. Only layout, never a number, is chosen here:
        floats are written as Python's shortest round-trip repr."""
        self.write_bytes(path, (json.dumps(obj, indent=2, sort_keys=True) + "\n").encode())

    def adopt(self, path: str | os.PathLike[str], sha: str) -> None:
        """Register an output that was already put into the store (e.g. a verified download)."""
        key = self._declared(path)
        self.store.materialize(sha, key)
        self._written[key] = sha

    def _declared(self, path: str | os.PathLike[str]) -> str:
        key = str(path)
        if key not in self.outputs:
            raise ArcbenchError(
                f"rule {self.rule}: {key} is not a declared output ({', '.join(self.outputs)})"
            )
        return key

    def resume(self) -> Resume:
        """The units an earlier, stopped run of this very job finished (see infra.resume); the
        job keeps its own there as it goes, and they are removed when it succeeds."""
        if self._resume is None:
            key = identity(self.rule, self.wildcards, self.params, self.inputs)
            self._resume = Resume(self.store.root / RESUME_FOLDER / key)
        return self._resume

    # finishing
    def opened(self, trace: tracing.Trace) -> list[dict[str, Any]]:
        """Every file the job body opened, from its OS-level trace (see tracing), classified.
        The record keeps each one that is not the interpreter, the OS or the code, and the
        count of those (recognised by where they are, not left out by omission)."""
        tracing.mark_end()
        paths = tracing.read_opens(trace.path, trace.root, trace.offset)
        own = set(self.outputs) | set(self._written.values())
        plugin = tuple(Path(p) for p in self.params.get("plugin_code") or ())  # its sources
        own_units = () if self._resume is None else (self._resume.folder,)
        places = tracing.Places(Path.cwd(), self.store, code=CODE + plugin, resumed=own_units)
        entries = tracing.resolve(paths, places, Records(self.store).producers, own)
        plain = ("system", "code", "store-internal")
        self.extra["opened_recognised"] = {k: sum(e["role"] == k for e in entries) for k in plain}
        return [e for e in entries if e["role"] not in plain]

    def finish(self) -> dict[str, Any]:
        """Hash inputs and outputs, then save the record; every declared output must exist."""
        for out in self.outputs:
            if out not in self._written:
                if not Path(out).is_file():
                    raise ArcbenchError(f"rule {self.rule}: declared output {out} was not written")
                self._written[out] = self.store.put_file(out)
        record = {
            "schema": RECORD_SCHEMA,
            "rule": self.rule,
            "wildcards": self.wildcards,
            "params": self.params,
            "code": self.params.get("code"),
            "inputs": [_file_entry(p) for p in self.inputs],
            "outputs": [_file_entry(p, self._written[p]) for p in self.outputs],
            "sources": self.sources,
            "git": git_state(),
            "python": sys.version.split()[0],
            "packages": package_versions(),
            "environment_lock_sha256": lock_hash(),
            "platform": platform.platform(),
            "host": execution_host(),
            "threads": self.threads,
            "torch": torch_state(),
            "process": process_usage(),
            "log": self.log,
            "start": self._start,
            "end": now(),
            **self.extra,
        }
        Records(self.store).save(record)
        return record


def torch_state() -> dict[str, Any] | None:
    """How torch ran in this job, if it ran at all (None: never imported): the thread count and
    whether deterministic algorithms were on, which every torch job's numerics rely on for its
    byte-identical outputs (`arcbench.runtime.configure_torch`); the record shows it held."""
    if not job_imported("torch"):  # a job server's child has torch loaded for every job
        return None
    torch = sys.modules["torch"]
    return {
        "deterministic": bool(torch.are_deterministic_algorithms_enabled()),
        "threads": int(torch.get_num_threads()),
    }


def process_usage() -> dict[str, Any]:
    """The job process's CPU seconds and peak memory so far, and whether a job server forked it.

    Snakemake's `benchmark:` files measure the process it started and its descendants; a job
    the job server ran is the server's child, not the started process's, so for it these are
    the measurements `arcbench timings` reads (`arcbench.infra.jobserver`). A forked child's
    CPU counts from the fork; its peak memory includes the server's preloaded modules, as a
    fresh interpreter's includes its imports."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)  # the job's waited-for processes
    cpu = own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime
    return {
        "job_server": served(),
        "cpu_s": round(cpu, 3),
        "max_rss_mb": round(max(own.ru_maxrss, children.ru_maxrss) / 1024, 1),
    }


def _file_entry(path: str, sha: str | None = None) -> dict[str, Any]:
    return {"path": path, "sha256": sha or sha256_file(path), "size": os.path.getsize(path)}


def trace_before_imports(smk: Any) -> None:
    """Run a rule with the param `trace: True` under strace now: in the traced job server when
    one runs (arcbench.infra.jobserver; the job exits here once the server's child has run
    it), else re-executed under strace. A traced rule's script calls this before its other
    imports: the untraced first pass would otherwise import torch, the simulators and the
    package for nothing before `job` re-executes it (3-5 s a job)."""
    if dict(smk.params.items()).get("trace"):
        delegate(smk)  # returns at once in the server's child, or where no server runs
        tracing.ensure_traced()  # returns at once in the traced process


@contextlib.contextmanager
def job(smk: Any) -> Iterator[Job]:
    """Run a rule's body as a recorded job; its log gets stdout, stderr and tqdm bars.

    A rule with the param `trace: True` runs under strace, and its record lists every workflow
    artifact the body opened (`opened`), for the leakage audit.

    On error the declared outputs are removed, so nothing half-made stays in `results/`; objects
    already put are complete by construction and become garbage for `arcbench store gc`.
    """
    from arcbench.runtime import configure_threads

    trace_before_imports(smk)  # a no-op when the script did so, as traced scripts do
    current = Job.from_snakemake(smk)
    trace = tracing.active()
    try:
        configure_threads(current.threads)
        with capture_log(current.log), current.store.shared():
            _note_threads(current, smk, trace)
            try:
                yield current
                if trace is not None:
                    current.extra["opened"] = current.opened(trace)
                current.finish()
                if current._resume is not None:
                    current._resume.clear()
            except BaseException:
                for out in current.outputs:
                    with contextlib.suppress(FileNotFoundError):
                        os.unlink(out)
                raise
    finally:
        # on every exit path: a failed job leaves no trace file behind (a server's outlives it)
        if trace is not None and not trace.shared:
            trace.path.unlink(missing_ok=True)


def _note_threads(current: Job, smk: Any, trace: tracing.Trace | None) -> None:
    """Say in the log when the job computes on more threads than Snakemake gave it (`--cores`
    below the config's count: the numerics follow the config, the job runs oversubscribed) and
    when a traced job runs threaded (see arcbench.infra.tracing: ptrace slows thread pools)."""
    given = int(smk.threads)
    if given < current.threads:
        print(f"note: {current.threads} threads (config) on {given} core(s) given by Snakemake")
    if trace is not None and current.threads > 1:
        print(f"note: traced job on {current.threads} threads; see arcbench.infra.tracing (cost)")
