"""Run records and lineage: for any artifact, which job made it, from what, with which code.

Each job writes one record (a store object, canonical JSON) holding its rule, wildcards, params,
code fingerprint, inputs and outputs by SHA-256, git state, package versions, the
`environment.lock` hash, platform, threads and times. Two indexes make it walkable:

    runs/<rule>/<key>.json                 latest record of a job (key = hash of rule + wildcards)
    index/sha256/ab/<output sha>/<record>  every record that produced those bytes

Lineage is then a walk from an output's hash to its record, to the hashes of its inputs, to their
records, down to sources (checkpoint URLs, committed files such as the config).
"""

from __future__ import annotations

import contextlib
import datetime as dt
import hashlib
import json
import os
import platform
import subprocess
import sys
import traceback
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any, BinaryIO

from arcbench import tracing
from arcbench.atomicio import atomic_write_bytes, atomic_writer
from arcbench.errors import ArcbenchError, NotAnArtifact
from arcbench.store import Store, resolve_root, sha256_file

RECORD_SCHEMA = "arcbench.run/1"
REPO_ROOT = Path(__file__).resolve().parents[2]
KEY_PACKAGES = (
    "numpy",
    "torch",
    "mujoco",
    "metaworld",
    "pymunk",
    "gymnasium",
    "pyarrow",
    "scipy",
    "statsmodels",
    "scikit-learn",
    "pandas",
    "snakemake",
)


def canonical_json(obj: Any) -> bytes:
    """Sorted-key, compact JSON: the same record always gives the same bytes (and hash)."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str).encode()


def job_key(rule: str, wildcards: dict[str, str]) -> str:
    """Stable name of a job: its rule plus wildcard values."""
    return hashlib.sha256(canonical_json({"rule": rule, "wildcards": wildcards})).hexdigest()[:24]


# -- environment facts --------------------------------------------------------------------------
def package_versions() -> dict[str, str | None]:
    """Versions of the packages whose behaviour can change results (simulators included)."""
    versions: dict[str, str | None] = {}
    for name in KEY_PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def git_state(repo: Path = REPO_ROOT) -> dict[str, Any]:
    """Commit and dirty flag of the code that ran (None outside a git checkout)."""
    try:
        commit = subprocess.run(
            ["git", "-C", str(repo), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        status = subprocess.run(
            ["git", "-C", str(repo), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return {"commit": None, "dirty": None}
    return {"commit": commit, "dirty": bool(status.strip())}


def lock_hash(repo: Path = REPO_ROOT) -> str | None:
    lock = repo / "environment.lock"
    return sha256_file(lock) if lock.is_file() else None


def _now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="milliseconds")


# -- the record store ---------------------------------------------------------------------------
class Records:
    """Run records kept in a `Store`, with the two indexes described in the module docstring."""

    def __init__(self, store: Store) -> None:
        self.store = store
        self.runs_dir = store.root / "runs"
        self.index_dir = store.root / "index" / "sha256"

    def save(self, record: dict[str, Any]) -> str:
        """Store a finished record and index it by each output hash; return the record's hash."""
        rec_sha = self.store.put_bytes(canonical_json(record))
        for out in record["outputs"]:
            entry = self.index_dir / out["sha256"][:2] / out["sha256"] / rec_sha
            entry.parent.mkdir(parents=True, exist_ok=True)
            entry.touch()
        pointer = (
            self.runs_dir / record["rule"] / f"{job_key(record['rule'], record['wildcards'])}.json"
        )
        atomic_write_bytes(pointer, canonical_json({"record": rec_sha}))
        return rec_sha

    def load(self, rec_sha: str) -> dict[str, Any]:
        return json.loads(self.store.read_bytes(rec_sha))

    def producers(self, sha: str) -> list[tuple[str, dict[str, Any]]]:
        """Every stored record that wrote bytes with this hash, newest first."""
        folder = self.index_dir / sha[:2] / sha
        if not folder.is_dir():
            return []
        found = [
            (entry.name, self.load(entry.name))
            for entry in folder.iterdir()
            if self.store.has(entry.name)
        ]
        return sorted(found, key=lambda item: item[1]["end"], reverse=True)

    def producer(self, path: str) -> tuple[str, dict[str, Any]]:
        """The latest record that wrote the current bytes of `path` at that path."""
        sha = sha256_file(path)
        for rec_sha, record in self.producers(sha):
            if any(o["path"] == path and o["sha256"] == sha for o in record["outputs"]):
                return rec_sha, record
        raise NotAnArtifact(
            f"{path}: no run record in store {self.store.root} wrote these bytes (sha256 {sha}) "
            "at this path; it was not produced by this workflow, or it was changed since"
        )

    def latest(self) -> Iterator[tuple[str, dict[str, Any]]]:
        """The latest record of every job ever run."""
        if not self.runs_dir.is_dir():
            return
        for pointer in sorted(self.runs_dir.glob("*/*.json")):
            rec_sha = json.loads(pointer.read_bytes())["record"]
            if self.store.has(rec_sha):
                yield rec_sha, self.load(rec_sha)

    def prune_dangling(self) -> None:
        """Drop index entries and pointers whose record object is gone (after a sweep)."""
        if self.index_dir.is_dir():
            for entry in self.index_dir.glob("*/*/*"):
                if not self.store.has(entry.name):
                    entry.unlink()
            for folder in self.index_dir.glob("*/*"):
                if folder.is_dir() and not any(folder.iterdir()):
                    folder.rmdir()
        if self.runs_dir.is_dir():
            for pointer in self.runs_dir.glob("*/*.json"):
                if not self.store.has(json.loads(pointer.read_bytes())["record"]):
                    pointer.unlink()


# -- one job ------------------------------------------------------------------------------------
@dataclass
class Job:
    """A job in progress: writes its outputs atomically, into `results/` and the store at once.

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
    _start: str = field(default_factory=_now)

    @classmethod
    def from_snakemake(cls, smk: Any) -> Job:
        """Read rule, wildcards, files, params and threads off Snakemake's `snakemake` object."""
        params = {name: value for name, value in smk.params.items()}
        return cls(
            rule=smk.rule,
            wildcards={k: str(v) for k, v in smk.wildcards.items()},
            inputs=[str(p) for p in smk.input],
            outputs=[str(p) for p in smk.output],
            params=params,
            threads=int(smk.threads),
            store=Store(resolve_root(smk.config.get("store"))),
            log=str(smk.log[0]) if len(smk.log) else None,
        )

    # writing outputs
    @contextlib.contextmanager
    def writer(self, path: str | os.PathLike[str]) -> Iterator[BinaryIO]:
        """An atomic binary writer for one declared output; the bytes also go into the store."""
        key = self._declared(path)
        with atomic_writer(key) as handle:
            yield handle
        self._written[key] = self.store.put_file(key)

    def write_bytes(self, path: str | os.PathLike[str], data: bytes) -> str:
        with self.writer(path) as handle:
            handle.write(data)
        return self._written[str(path)]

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

    # finishing
    def opened(self, trace: Path) -> list[dict[str, Any]]:
        """The workflow artifacts the job body opened, from its OS-level trace (see tracing)."""
        tracing.mark_end()
        paths = tracing.read_opens(trace)
        own = set(self.outputs) | set(self._written.values())
        return tracing.resolve(paths, Path.cwd(), self.store, Records(self.store).producers, own)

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
            "threads": self.threads,
            "log": self.log,
            "start": self._start,
            "end": _now(),
            **self.extra,
        }
        Records(self.store).save(record)
        return record


def _file_entry(path: str, sha: str | None = None) -> dict[str, Any]:
    return {"path": path, "sha256": sha or sha256_file(path), "size": os.path.getsize(path)}


@contextlib.contextmanager
def job(smk: Any) -> Iterator[Job]:
    """Run a rule's body as a recorded job; its log gets stdout, stderr and tqdm bars.

    A rule with the param `trace: True` runs under strace, and its record lists every workflow
    artifact the body opened (`opened`), for the leakage audit.

    On error the declared outputs are removed, so nothing half-made stays in `results/`; objects
    already put are complete by construction and become garbage for `arcbench store gc`.
    """
    from arcbench.runtime import configure_threads

    current = Job.from_snakemake(smk)
    if current.params.get("trace"):
        tracing.ensure_traced()  # re-executes this process under strace; returns once traced
    configure_threads(current.threads)
    trace = tracing.active()
    with _redirect_to_log(current.log), current.store._lock(exclusive=False):
        if trace is not None and current.threads > 1:
            print(f"note: traced job on {current.threads} threads; see arcbench.tracing (cost)")
        try:
            yield current
            if trace is not None:
                current.extra["opened"] = current.opened(trace)
                trace.unlink()
            current.finish()
        except BaseException:
            for out in current.outputs:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(out)
            raise


@contextlib.contextmanager
def _redirect_to_log(log: str | None) -> Iterator[None]:
    """Send stdout and stderr to the job log, at the fd level too, so output from C extensions
    and tqdm bars land there as well as Python prints and the traceback of a failure."""
    if log is None:
        yield
        return
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    sys.stdout.flush()
    sys.stderr.flush()
    saved_fds = os.dup(1), os.dup(2)
    saved_streams = sys.stdout, sys.stderr
    with open(log, "a", buffering=1) as handle:
        os.dup2(handle.fileno(), 1)
        os.dup2(handle.fileno(), 2)
        sys.stdout = sys.stderr = handle
        try:
            yield
        except BaseException:
            traceback.print_exc(file=handle)
            raise
        finally:
            handle.flush()
            sys.stdout, sys.stderr = saved_streams
            os.dup2(saved_fds[0], 1)
            os.dup2(saved_fds[1], 2)
            os.close(saved_fds[0])
            os.close(saved_fds[1])


# -- lineage ------------------------------------------------------------------------------------
def lineage(store: Store, path: str | os.PathLike[str]) -> dict[str, Any]:
    """The lineage tree of a workflow artifact, as nested dicts (artifact -> job -> inputs)."""
    records = Records(store)
    target = Path(path)
    if not target.is_file():
        raise NotAnArtifact(f"{path}: no such file")
    sha = sha256_file(target)
    if not records.producers(sha):
        raise NotAnArtifact(
            f"{path}: not a workflow artifact (sha256 {sha} has no run record in store {store.root}); "
            "it was not produced by this workflow, or it was changed after it was produced"
        )
    return _node(records, str(path), sha, {})


def _node(records: Records, path: str, sha: str, seen: dict[str, dict[str, Any]]) -> dict[str, Any]:
    producers = records.producers(sha)
    node: dict[str, Any] = {"path": path, "sha256": sha, "in_store": records.store.has(sha)}
    if not producers:
        node["job"] = None  # a source: committed file or external input
        return node
    rec_sha, record = next(
        ((s, r) for s, r in producers if any(o["path"] == path for o in r["outputs"])), producers[0]
    )
    if rec_sha in seen:
        node["job"] = {
            "record": rec_sha,
            "rule": record["rule"],
            "wildcards": record["wildcards"],
            "repeated": True,
        }
        return node
    job_info = {
        "record": rec_sha,
        **{
            k: record[k]
            for k in ("rule", "wildcards", "code", "git", "packages", "start", "end", "sources")
        },
    }
    job_info["environment_lock_sha256"] = record["environment_lock_sha256"]
    seen[rec_sha] = job_info
    job_info["inputs"] = [_node(records, i["path"], i["sha256"], seen) for i in record["inputs"]]
    node["job"] = job_info
    return node


def format_tree(tree: dict[str, Any]) -> str:
    """Human-readable lineage, one artifact or job per line."""
    lines: list[str] = []

    def artifact(node: dict[str, Any], prefix: str, last: bool, top: bool) -> None:
        branch = "" if top else ("└─ " if last else "├─ ")
        lines.append(f"{prefix}{branch}{node['path']}  sha256:{node['sha256'][:16]}")
        child_prefix = prefix + ("" if top else ("   " if last else "│  "))
        job_info = node["job"]
        if job_info is None:
            lines.append(f"{child_prefix}   (source file)")
            return
        wc = " ".join(f"{k}={v}" for k, v in job_info["wildcards"].items())
        if job_info.get("repeated"):
            lines.append(f"{child_prefix}   <- {job_info['rule']} [{wc}] (shown above)")
            return
        git = job_info["git"]
        commit = (git["commit"] or "no-git")[:10] + (" dirty" if git["dirty"] else "")
        lines.append(
            f"{child_prefix}   <- rule {job_info['rule']} [{wc}] code {str(job_info['code'])[:12]} git {commit}"
        )
        pkgs = " ".join(f"{k}={v}" for k, v in job_info["packages"].items() if v)
        lines.append(f"{child_prefix}      packages: {pkgs}")
        for src in job_info["sources"]:
            lines.append(f"{child_prefix}      source: {src.get('url')} sha256:{src.get('sha256')}")
        kids = job_info["inputs"]
        for i, kid in enumerate(kids):
            artifact(kid, child_prefix + "   ", i == len(kids) - 1, False)

    artifact(tree, "", True, True)
    return "\n".join(lines)


def format_dot(tree: dict[str, Any]) -> str:
    """Graphviz: artifacts as boxes, jobs as ellipses, edges in the direction data flowed."""
    lines = ["digraph lineage {", "  rankdir=BT;"]
    done: set[str] = set()

    def visit(node: dict[str, Any]) -> str:
        art = f"a_{node['sha256'][:16]}"
        if art not in done:
            done.add(art)
            lines.append(f'  {art} [shape=box,label="{node["path"]}\\n{node["sha256"][:12]}"];')
        job_info = node["job"]
        if job_info is not None:
            jid = f"j_{job_info['record'][:16]}"
            lines.append(f"  {jid} -> {art};")
            if jid not in done:
                done.add(jid)
                wc = ",".join(f"{k}={v}" for k, v in job_info["wildcards"].items())
                lines.append(f'  {jid} [shape=ellipse,label="{job_info["rule"]}\\n{wc}"];')
                for src in job_info.get("sources", []):
                    sid = f"s_{str(src.get('sha256'))[:16]}"
                    lines.append(f'  {sid} [shape=note,label="{src.get("url")}"];')
                    lines.append(f"  {sid} -> {jid};")
                for kid in job_info.get("inputs", []):
                    lines.append(f"  {visit(kid)} -> {jid};")
        return art

    visit(tree)
    lines.append("}")
    return "\n".join(dict.fromkeys(lines))


# -- garbage collection -------------------------------------------------------------------------
def live_objects(store: Store, roots: Iterable[Path]) -> set[str]:
    """Every object in the transitive lineage of the given files (their bytes and records)."""
    records = Records(store)
    keep: set[str] = set()
    todo = [sha256_file(p) for p in roots if p.is_file()]
    while todo:
        sha = todo.pop()
        if sha in keep:
            continue
        keep.add(sha)
        for rec_sha, record in records.producers(sha):
            keep.add(rec_sha)
            todo.extend(i["sha256"] for i in record["inputs"])
    return keep


def gc(store: Store, root_dirs: Iterable[Path], dry_run: bool = True) -> list[str]:
    """Remove objects outside the lineage of the files now under `root_dirs`.

    The live set is computed while holding the store's exclusive lock, and jobs hold the shared
    lock while they run, so no object of a job in flight can be collected.
    """
    files = sorted(p for d in root_dirs if d.is_dir() for p in d.rglob("*") if p.is_file())
    doomed = store.sweep(lambda: live_objects(store, files), dry_run=dry_run)
    if not dry_run:
        Records(store).prune_dangling()
    return doomed
