"""The job server runs a job as the job's own process would: its argv, working directory,
environment and streams, its exit status and its signals; and when there is none, the job runs
where it was started."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import textwrap
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from arcbench.infra import jobserver, tracing

# A job script as Snakemake runs one: `snakemake` stands for the object its preamble builds.
JOB = """\
import sys
from types import SimpleNamespace

snakemake = SimpleNamespace(params={{"trace": {trace}}})

from arcbench.infra.jobserver import delegate

delegate(snakemake)

{body}
"""


def _started(folder: Path, traced: bool) -> Iterator[jobserver.Server]:
    name = jobserver.TRACED_ADDRESS_ENV if traced else jobserver.ADDRESS_ENV
    before = os.environ.get(name)
    started = jobserver.start(folder / "logs" / "job_server.log", traced)
    yield started
    started.stop()
    if before is None:
        os.environ.pop(name, None)
    else:
        os.environ[name] = before


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[jobserver.Server]:
    yield from _started(tmp_path_factory.mktemp("jobserver"), False)


@pytest.fixture(scope="module")
def traced_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[jobserver.Server]:
    yield from _started(tmp_path_factory.mktemp("traced-jobserver"), True)


def _script(folder: Path, body: str, trace: bool = False) -> Path:
    script = folder / "job.py"
    script.write_text(JOB.format(trace=trace, body=textwrap.dedent(body)))
    return script


SERVERS = (jobserver.ADDRESS_ENV, jobserver.TRACED_ADDRESS_ENV)


def _run(
    script: Path, cwd: Path, address: str | None, *, traced: bool = False, **env: str
) -> subprocess.CompletedProcess:
    environ = {k: v for k, v in os.environ.items() if k not in SERVERS} | env
    if address is not None:
        environ[jobserver.TRACED_ADDRESS_ENV if traced else jobserver.ADDRESS_ENV] = address
    return subprocess.run(
        [sys.executable, str(script), "an-argument"],
        cwd=cwd,
        env=environ,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_a_job_runs_in_the_server_as_in_its_own_process(
    server: jobserver.Server, tmp_path: Path
) -> None:
    body = """
    import os
    from arcbench.infra.jobserver import job_imported, served
    print("out", os.getcwd(), sys.argv[1:], os.environ["JOB_VALUE"], os.getppid())
    print("err", served(), job_imported("json"), job_imported("torch"), file=sys.stderr)
    import json
    print("imported", job_imported("json"), "torch" in sys.modules)
    sys.exit(3)
    """
    script = _script(tmp_path, body)
    work = tmp_path / "work"
    work.mkdir()
    done = _run(script, work, server.address, JOB_VALUE="from-the-job")
    assert done.returncode == 3, done.stderr
    out = done.stdout.splitlines()
    assert out[0].startswith(f"out {work} ['an-argument'] from-the-job ")
    assert int(out[0].split()[-1]) == server.process.pid  # forked by the server
    # the server has torch loaded; the job did not import it, and job_imported says so
    assert out[1] == "imported True True"
    assert done.stderr.strip() == "err True False False"
    assert "job job.py: pid" in server.log.read_text()


def test_without_a_server_the_job_runs_where_it_started(tmp_path: Path) -> None:
    body = """
    import os
    from arcbench.infra.jobserver import served
    print(served(), os.getppid() == int(os.environ["PARENT"]))
    """
    script = _script(tmp_path, body)
    parent = str(os.getpid())
    assert _run(script, tmp_path, None, PARENT=parent).stdout == "False True\n"
    gone = f"arcbench-test-no-server-{os.getpid()}"  # an address nothing listens at
    assert _run(script, tmp_path, gone, PARENT=parent).stdout == "False True\n"


def test_a_server_that_closes_before_forking_leaves_the_job_here(tmp_path: Path) -> None:
    """A server stopping under a job's request closes its connection before any fork: the job
    has not run anywhere, so it runs in its own process."""
    address = f"arcbench-test-closing-{os.getpid()}"
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind("\0" + address)
    listener.listen(1)
    script = _script(tmp_path, "from arcbench.infra.jobserver import served\nprint(served())\n")
    client = subprocess.Popen(
        [sys.executable, str(script)],
        env=os.environ | {jobserver.ADDRESS_ENV: address},
        stdout=subprocess.PIPE,
        text=True,
    )
    conn, _ = listener.accept()
    conn.close()
    listener.close()
    out, _ = client.communicate(timeout=60)
    assert (client.returncode, out) == (0, "False\n")


def test_a_traced_job_goes_only_to_the_traced_server(
    server: jobserver.Server, tmp_path: Path
) -> None:
    """A traced job must run under strace, which the plain server's fork would escape."""
    body = "from arcbench.infra.jobserver import served\nprint(served())\n"
    assert _run(_script(tmp_path, body, True), tmp_path, server.address).stdout == "False\n"


# A traced job: opens a file in its main thread, one in a thread and one in a child process,
# marks its end, opens one more, and prints what its part of the server's trace holds.
TRACED_BODY = """
import os, threading
from pathlib import Path
from arcbench.infra import tracing
from arcbench.infra.jobserver import served

def read(name):
    Path(name).read_bytes()

read("main.txt")
worker = threading.Thread(target=read, args=("thread.txt",))
worker.start()
worker.join()
pid = os.fork()
if pid == 0:
    read("child.txt")
    os._exit(0)
os.waitpid(pid, 0)
trace = tracing.active()
tracing.mark_end()
read("after.txt")
opens = tracing.read_opens(trace.path, trace.root, trace.offset)
print(served(), trace.shared, sorted(Path(p).name for p in opens if p.endswith(".txt")))
"""
# Another traced job, beside it: reads a file of the first job's folder, over and over.
BESIDE_BODY = """
from pathlib import Path
while True:
    Path("../other.txt").read_bytes()
"""


def test_a_traced_job_reads_its_own_part_of_the_servers_trace(
    traced_server: jobserver.Server, tmp_path: Path
) -> None:
    """The traced server's jobs share its one trace: each finds its own opens - its threads'
    and children's too - and none of a job that runs beside it."""
    for name in ("main", "thread", "child", "after", "other"):
        (tmp_path / f"{name}.txt").write_text(name)
    (tmp_path / "beside").mkdir()
    beside = subprocess.Popen(
        [sys.executable, str(_script(tmp_path / "beside", BESIDE_BODY, True))],
        cwd=tmp_path / "beside",
        env=os.environ | {jobserver.TRACED_ADDRESS_ENV: traced_server.address},
    )
    try:
        script = _script(tmp_path, TRACED_BODY, True)
        done = _run(script, tmp_path, traced_server.address, traced=True)
    finally:
        beside.terminate()
        beside.wait(timeout=30)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "True True ['child.txt', 'main.txt', 'thread.txt']\n"
    assert "job job.py: pid" in traced_server.log.read_text()


def test_a_stopped_traced_server_leaves_no_trace(tmp_path: Path) -> None:
    before = os.environ.get(jobserver.TRACED_ADDRESS_ENV)
    server = jobserver.start(tmp_path / "job_server.log", traced=True)
    if before is not None:
        os.environ[jobserver.TRACED_ADDRESS_ENV] = before
    else:
        os.environ.pop(jobserver.TRACED_ADDRESS_ENV)
    assert server.trace is not None and server.trace.is_file()
    server.stop()
    assert server.process.returncode is not None and not server.trace.exists()


def test_a_traced_server_without_strace_is_a_clear_error_and_leaves_no_trace_file(
    tmp_path: Path, monkeypatch
) -> None:
    before = os.environ.get(jobserver.TRACED_ADDRESS_ENV)
    monkeypatch.setenv("PATH", str(tmp_path / "bin"))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    with pytest.raises(tracing.TracingUnavailable, match="needs strace"):
        jobserver.start(tmp_path / "server.log", traced=True)
    assert os.environ.get(jobserver.TRACED_ADDRESS_ENV) == before
    assert list(tmp_path.iterdir()) == []


def test_a_failing_job_fails_with_its_traceback(server: jobserver.Server, tmp_path: Path) -> None:
    script = _script(tmp_path, 'raise ValueError("the job\'s own error")\n')
    done = _run(script, tmp_path, server.address)
    assert done.returncode == 1
    assert "ValueError: the job's own error" in done.stderr


def _wait_gone(pid: int) -> bool:
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if not Path(f"/proc/{pid}").exists():
            return True
        time.sleep(0.05)
    return False


def _started_child(server: jobserver.Server, tmp_path: Path) -> tuple[subprocess.Popen, int]:
    """A job that has started in the server and sleeps; its process and the child's pid."""
    script = _script(tmp_path, "import os, time\nprint(os.getpid(), flush=True)\ntime.sleep(600)\n")
    client = subprocess.Popen(
        [sys.executable, str(script)],
        env=os.environ | {jobserver.ADDRESS_ENV: server.address},
        stdout=subprocess.PIPE,
        text=True,
    )
    assert client.stdout is not None
    return client, int(client.stdout.readline())


def test_a_job_stopped_by_a_signal_ends_by_it(server: jobserver.Server, tmp_path: Path) -> None:
    """Snakemake stops a job by signalling its process: the signal reaches the forked child,
    and the job's process ends by it, as a job running in it would."""
    client, child = _started_child(server, tmp_path)
    client.send_signal(signal.SIGTERM)
    assert client.wait(timeout=30) == -signal.SIGTERM
    assert _wait_gone(child)


def test_a_killed_job_takes_its_child_with_it(server: jobserver.Server, tmp_path: Path) -> None:
    client, child = _started_child(server, tmp_path)
    client.kill()
    client.wait(timeout=30)
    assert _wait_gone(child)
    assert server.process.poll() is None  # the server goes on serving
