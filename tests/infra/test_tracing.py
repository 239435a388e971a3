"""OS-level open tracing: parsing strace's output and resolving paths to artifacts."""

from __future__ import annotations

import importlib.util
import os
import sys
import tempfile
from pathlib import Path

import pytest

from arcbench.infra import tracing
from arcbench.infra.store import Store, sha256_file

TRACE = """\
101 openat(AT_FDCWD</w>, "results/candidates/wall/test/anchors.parquet", O_RDONLY) = 3</w/results/candidates/wall/test/anchors.parquet>
101 openat(AT_FDCWD</w>, "out.tmp", O_WRONLY|O_CREAT|O_TRUNC, 0666) = 4</w/results/out.tmp>
102 openat(AT_FDCWD</w>, "results", O_RDONLY|O_DIRECTORY) = 5</w/results>
103 openat(AT_FDCWD</w>, "/w/results/models/wall/dinov2/encoder.pth", O_RDONLY|O_CLOEXEC <unfinished ...>
103 <... openat resumed>) = 6</w/results/models/wall/dinov2/encoder.pth>
101 openat(AT_FDCWD</w>, "missing", O_RDONLY) = -1 ENOENT (No such file or directory)
101 openat(AT_FDCWD</w>, "gone", O_RDONLY) = 7</w/tmp/gone (deleted)>
101 openat(AT_FDCWD</w>, "results/candidates/wall/test/anchors.parquet", O_RDONLY) = 3</w/results/candidates/wall/test/anchors.parquet>
104 openat(AT_FDCWD</w>, "logs/score.log", O_WRONLY|O_CREAT|O_APPEND|O_CLOEXEC, 0666 <unfinished ...>
101 openat(AT_FDCWD</w>, "missing-too", O_RDONLY) = -1 ENOENT (No such file or directory)
104 <... openat resumed>) = 6</w/logs/score.log>
101 openat(AT_FDCWD</w>, "{marker}", O_RDONLY <unfinished ...>
104 openat(AT_FDCWD</w>, "a-dir", O_RDONLY|O_DIRECTORY) = 7</w/a-dir>
101 <... openat resumed>) = -1 ENOENT (No such file or directory)
101 openat(AT_FDCWD</w>, "results/candidates/wall/test/costs.parquet", O_RDONLY) = 3</w/results/candidates/wall/test/costs.parquet>
"""


def test_read_opens_keeps_reads_before_the_marker(tmp_path: Path) -> None:
    trace = tmp_path / "t.strace"
    trace.write_text(TRACE.format(marker=tracing.MARKER))
    assert tracing.read_opens(trace) == [
        "/w/results/candidates/wall/test/anchors.parquet",  # once, though opened twice
        "/w/results/models/wall/dinov2/encoder.pth",  # from the resumed line
    ]  # writes (also one whose line another call interrupted), directories, failures, deleted
    # files and opens after the marker (also one whose line was interrupted) are not reads


# A traced job server's trace: 200 is the server, 300 and 400 the jobs it forked; 300 starts a
# thread 301 (whose own line comes before the resumed clone3 that made it) and a process 302.
SERVER_TRACE = """\
200 openat(AT_FDCWD</w>, "/w/before.txt", O_RDONLY) = 3</w/before.txt>
300 openat(AT_FDCWD</w>, "/w/an-earlier-300.txt", O_RDONLY) = 3</w/an-earlier-300.txt>
1300 openat(AT_FDCWD</w>, "/w/split.txt", O_RDONLY) = 3</w/split.txt>
{offset}200 clone(child_stack=NULL, flags=CLONE_CHILD_CLEARTID|SIGCHLD, child_tidptr=0x1) = 300
300 clone3({{flags=CLONE_VM|CLONE_THREAD, exit_signal=0}} <unfinished ...>
301 openat(AT_FDCWD</w>, "/w/thread.txt", O_RDONLY) = 4</w/thread.txt>
200 clone(child_stack=NULL, flags=CLONE_CHILD_CLEARTID|SIGCHLD, child_tidptr=0x1) = 400
400 openat(AT_FDCWD</w>, "/w/other-job.txt", O_RDONLY) = 3</w/other-job.txt>
300 <... clone3 resumed> => {{parent_tid=[301]}}, 88) = 301
301 clone(child_stack=NULL, flags=CLONE_CHILD_CLEARTID|SIGCHLD, child_tidptr=0x1) = 302
302 openat(AT_FDCWD</w>, "/w/grandchild.txt", O_RDONLY) = 3</w/grandchild.txt>
300 openat(AT_FDCWD</w>, "/w/main.txt", O_RDONLY) = 5</w/main.txt>
400 openat(AT_FDCWD</w>, "{marker}", O_RDONLY) = -1 ENOENT (No such file or directory)
300 openat(AT_FDCWD</w>, "{marker}", O_RDONLY) = -1 ENOENT (No such file or directory)
301 openat(AT_FDCWD</w>, "/w/after.txt", O_RDONLY) = 6</w/after.txt>
"""


def test_a_served_job_reads_its_own_process_tree_of_the_shared_trace(tmp_path: Path) -> None:
    """In a traced job server's one trace, a job's opens are those of its process, its threads
    and its children - found even where a thread's line precedes its spawn's - after where the
    server's trace stood at its fork, up to its own end marker; not the server's, nor another
    job's, nor those of an earlier process with the same pid."""
    head, tail = SERVER_TRACE.format(marker=tracing.MARKER, offset="\0").split("\0")
    trace = tmp_path / "server.strace"
    trace.write_text(head + tail)
    opens = tracing.read_opens(trace, 300, len(head.encode()))
    assert opens == ["/w/thread.txt", "/w/grandchild.txt", "/w/main.txt"]
    assert tracing.read_opens(trace, 400, len(head.encode())) == ["/w/other-job.txt"]
    # an offset inside a line (the server's trace grows as it is read): from the next line on
    last = head.splitlines()[-1]  # `1300 openat(...`, cut after its 1: it would read as pid 300
    inside = len(head.encode()) - len(last)
    assert tracing.read_opens(trace, 300, inside) == opens


def test_a_module_read_from_its_cache_or_its_source_is_the_same_read(tmp_path: Path) -> None:
    """A valid `.pyc` is read alone, a stale one beside its source, no cache means the source
    only: three runs of one job that left different caches behind see the same files."""
    source = tmp_path / "pkg" / "m.py"
    source.parent.mkdir()
    source.write_text("X = 1\n")
    cache = Path(importlib.util.cache_from_source(str(source)))
    orphan = tmp_path / "other" / "__pycache__" / "gone.cpython-311.pyc"  # no source: kept
    line = '101 openat(AT_FDCWD</w>, "f", O_RDONLY|O_CLOEXEC) = 3<{}>\n'
    marker = f'101 openat(AT_FDCWD</w>, "{tracing.MARKER}", O_RDONLY) = -1 ENOENT\n'
    runs = [[cache], [source, cache], [source]]
    seen = []
    for i, opened in enumerate(runs):
        trace = tmp_path / f"run{i}.strace"
        trace.write_text("".join(line.format(p) for p in [*opened, orphan]) + marker)
        seen.append(tracing.read_opens(trace))
    assert seen == [[str(source), str(orphan)]] * 3


def test_read_opens_without_marker_is_an_error(tmp_path: Path, monkeypatch) -> None:
    trace = tmp_path / "t.strace"
    trace.write_text('101 openat(AT_FDCWD, "a", O_RDONLY) = 3</a>\n')
    monkeypatch.setattr(tracing, "_WAIT_S", 0.1)
    with pytest.raises(tracing.TracingUnavailable, match="marker never reached"):
        tracing.read_opens(trace)


def test_resolve_maps_results_files_and_store_objects_to_artifacts(tmp_path: Path) -> None:
    store = Store(tmp_path / "store")
    costs = tmp_path / "results" / "candidates" / "wall" / "test" / "costs.parquet"
    costs.parent.mkdir(parents=True)
    costs.write_bytes(b"costs bytes")
    sha = store.put_file(costs)
    other = store.put_bytes(b"no record made these")
    record = {"outputs": [{"path": "results/candidates/wall/test/costs.parquet", "sha256": sha}]}

    def producers(s: str) -> list:
        return [("rec", record)] if s == sha else []

    loose = tmp_path / "notes.parquet"  # in the working directory, outside the layout
    loose.write_bytes(b"costs bytes")
    paths = [
        str(costs),
        str(store.object_path(sha)),
        str(store.object_path(other)),
        str(tmp_path / "src" / "module.py"),  # the code
        str(tmp_path / "results"),  # a directory
        str(loose),
        str(store.root / "lock"),
        sys.executable,
    ]
    places = tracing.Places(tmp_path, store, code=(tmp_path / "src",))
    entries = tracing.resolve(paths, places, producers)
    assert [(e["via"], e["artifact"], e["role"], e["split"]) for e in entries] == [
        ("workdir", "results/candidates/wall/test/costs.parquet", "costs", "test"),
        ("store", "results/candidates/wall/test/costs.parquet", "costs", "test"),
        ("store", None, "unknown", None),
        ("code", None, "code", None),
        ("unlisted", None, "unlisted", None),
        ("store-internal", None, "store-internal", None),
        ("system", None, "system", None),
    ]
    assert entries[0]["sha256"] == sha256_file(costs) == entries[1]["sha256"]
    assert entries[4]["sha256"] == sha  # copied bytes are hashed, for the audit's content check
    own = tracing.resolve(paths, places, producers, own={sha, other})
    assert [e["via"] for e in own][:1] == ["workdir"] and "store" not in [e["via"] for e in own]


def test_only_the_jobs_own_kept_units_are_left_out(tmp_path: Path) -> None:
    store = Store(tmp_path / "store")
    mine, theirs = store.root / "resume" / "mine", store.root / "resume" / "theirs"
    for folder in (mine, theirs):
        folder.mkdir(parents=True)
        (folder / "u.npz").write_bytes(b"units")
    places = tracing.Places(tmp_path, store, resumed=(mine,))
    entries = tracing.resolve([str(mine / "u.npz"), str(theirs / "u.npz")], places, lambda s: [])
    assert [(e["path"], e["role"]) for e in entries] == [
        ("store:resume/theirs/u.npz", "store-other")
    ]


def test_missing_strace_is_a_clear_error_and_leaves_no_trace_file(
    tmp_path: Path, monkeypatch
) -> None:
    monkeypatch.delenv(tracing.TRACE_ENV, raising=False)
    monkeypatch.setenv("PATH", str(tmp_path / "bin"))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    with pytest.raises(tracing.TracingUnavailable, match="needs strace"):
        tracing.ensure_traced()
    assert os.environ.get(tracing.TRACE_ENV) is None
    assert list(tmp_path.iterdir()) == []
