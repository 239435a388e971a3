"""Shared fixtures: a local HTTP server, and one smoke build of the DAG per test session.

The smoke build runs from a copy of the repository (so tests may edit its modules to check
partial rebuilds) in a temporary working directory with its own store.
"""

from __future__ import annotations

import compileall
import hashlib
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
REPO_PARTS = (
    "Snakefile",
    "config.yaml",
    "environment.lock",
    "workflow",
    "src",
    "locks",
    "examples",
    "profiles",
)


def compile_package(repo: Path) -> None:
    """Write the bytecode of `repo`'s package once, so that no job compiles it again. Every job
    and Snakemake start imports `arcbench` afresh; where PYTHONDONTWRITEBYTECODE is set, none of
    them may write a `.pyc`, and each would compile every module it imports again. Up-to-date
    files are skipped; a module edited later is compiled again by the interpreter, which checks
    each `.pyc` against its source's mtime and size (and the job trace names a module by its
    source either way: `arcbench.infra.tracing.module_source`)."""
    compileall.compile_dir(repo / "src", quiet=1)


def copy_repo(dest: Path) -> Path:
    """Copy what the workflow needs (not .venv, results or caches) to `dest`, with the package's
    bytecode (copied with the sources' mtimes, so it stays valid; see `compile_package`)."""
    dest.mkdir(parents=True)
    ignore = shutil.ignore_patterns("*.egg-info", ".snakemake")
    for part in REPO_PARTS:
        src = REPO / part
        if src.is_dir():
            shutil.copytree(src, dest / part, ignore=ignore)
        elif src.is_file():
            shutil.copy2(src, dest / part)
    compile_package(dest)
    return dest


def run_record(rule: str, wildcards: dict[str, str], seconds: int) -> dict:
    """A minimal run record of a job that took `seconds` (the timings' and estimates' input)."""
    return {
        "rule": rule,
        "wildcards": wildcards,
        "start": "2026-01-01T10:00:00+00:00",
        "end": f"2026-01-01T10:{seconds // 60:02d}:{seconds % 60:02d}+00:00",
        "outputs": [],
    }


@dataclass
class Workflow:
    """A working directory with its own store and config overlay, running a given repo copy."""

    repo: Path
    workdir: Path
    overlay: dict = field(default_factory=dict)

    @property
    def store(self) -> Path:
        return self.workdir / ".arcbench" / "store"

    @property
    def env(self) -> dict[str, str]:
        env = {k: v for k, v in os.environ.items() if k != "ARCBENCH_STORE"}
        env["PYTHONPATH"] = str(self.repo / "src")
        return env

    def write_overlay(self) -> Path:
        path = self.workdir / "overlay.yaml"
        path.write_text(yaml.safe_dump({"store": str(self.store), **self.overlay}))
        return path

    def command(self, *args: str) -> list[str]:
        """The Snakemake command line for this working directory, its overlay and 2 cores."""
        return [
            str(BIN / "snakemake"),
            "-s", str(self.repo / "Snakefile"),
            "--directory", str(self.workdir),
            "--configfile", str(self.write_overlay()),
            "--cores", "2",
            *args,
        ]  # fmt: skip

    def snakemake(self, *args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
        cmd = self.command(*args)
        proc = subprocess.run(cmd, capture_output=True, text=True, env=self.env)
        if check and proc.returncode != 0:
            raise AssertionError(
                f"snakemake {' '.join(args)} failed:\n{proc.stdout}\n{proc.stderr}"
            )
        return proc

    def arcbench(self, *args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [str(BIN / "arcbench"), "--store", str(self.store), *args],
            capture_output=True,
            text=True,
            cwd=self.workdir,
            env=self.env,
        )


def input_sources(tree: dict) -> set[str]:
    """The download URLs recorded by the jobs that made a lineage tree's direct inputs."""
    return {
        src["url"]
        for node in tree["job"]["inputs"]
        if node["job"]
        for src in node["job"].get("sources", [])
    }


def reruns_after_edit(smoke: Workflow, module: str) -> dict[str, int]:
    """Rule -> job count a dry run of the smoke targets schedules once `module` (a path in the
    smoke build's repository copy) is edited; the module is restored afterwards."""
    path = smoke.repo / module
    original = path.read_text()
    try:
        path.write_text(original + "\n# an edit\n")
        return scheduled_jobs(smoke.snakemake("-n", *SMOKE_TARGETS).stdout)
    finally:
        path.write_text(original)


def scheduled_jobs(dry_run_stdout: str) -> dict[str, int]:
    """Rule -> job count from the 'Job stats' table of a dry run (empty when nothing to do)."""
    counts: dict[str, int] = {}
    lines = dry_run_stdout.splitlines()
    if "Job stats:" not in lines:
        return counts
    for line in lines[lines.index("Job stats:") + 3 :]:
        parts = line.split()
        if len(parts) != 2 or parts[0] == "total":
            break
        if parts[0] != "all":  # the target rule has no outputs, so a dry run always lists it
            counts[parts[0]] = int(parts[1])
    return counts


def make_checkpoint_source(folder: Path, size: int = 300_000) -> tuple[Path, str]:
    """A file to serve as a checkpoint download, with its sha256."""
    folder.mkdir(parents=True, exist_ok=True)
    data = hashlib.sha256(b"arcbench-test").digest() * (size // 32)
    path = folder / "checkpoint.pth"
    path.write_bytes(data)
    return path, hashlib.sha256(data).hexdigest()


SMOKE_TARGETS = ("all", "resources/checkpoints/local_test.pth")


@dataclass
class SmokeBuild:
    """The smoke build running in the background: its workflow, process and output files."""

    wf: Workflow
    proc: subprocess.Popen[bytes]
    stdout: Path
    stderr: Path
    done: Path  # created when the build has ended, for the other xdist worker

    def wait(self) -> Workflow:
        """The built workflow, once Snakemake has finished; its output if it failed."""
        returncode = self.proc.wait()
        self.done.touch()
        if returncode != 0:
            raise AssertionError(
                f"the smoke build failed:\n{self.stdout.read_text()}\n{self.stderr.read_text()}"
            )
        return self.wf

    def stop(self) -> None:
        """Stop a build that no test waited for (the session ended early, e.g. on Ctrl-C): SIGINT,
        on which Snakemake kills its running jobs (on SIGTERM it would let them finish first)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            self.proc.wait()
        self.done.touch()


def start_smoke_build(tmp_path_factory: pytest.TempPathFactory) -> SmokeBuild:
    """Start the smoke-scale DAG in the background, from a private copy of the repository."""
    base = tmp_path_factory.mktemp("smoke")
    source, sha = make_checkpoint_source(base / "upstream")
    wf = Workflow(
        repo=copy_repo(base / "repo"),
        workdir=base / "work",
        overlay={
            "scale": "smoke",
            "checkpoints": {"local_test": {"url": source.as_uri(), "sha256": sha}},
        },
    )
    wf.workdir.mkdir()
    out, err = base / "build.stdout", base / "build.stderr"
    with out.open("wb") as stdout, err.open("wb") as stderr:
        proc = subprocess.Popen(
            wf.command(*SMOKE_TARGETS), stdout=stdout, stderr=stderr, env=wf.env
        )
    return SmokeBuild(wf, proc, out, err, shared_temp(tmp_path_factory) / SMOKE_DONE)


# The tests that share one session resource run in one pytest-xdist group (`make test` runs
# `-n 2 --dist loadgroup`): every user of the smoke build (tests that run Snakemake in its
# working directory or edit its repository copy must not overlap), and of the SLURM cluster
# (one per machine: its daemons listen on fixed ports).
SERIAL_FIXTURES = ("smoke", "slurm_cluster")


def pytest_sessionstart(session: pytest.Session) -> None:
    """Compile the checkout's package once (`compile_package`): the DAG tests with builds of
    their own run it, job after job. Under xdist the controller does it, before any worker."""
    if not in_xdist_worker():
        compile_package(REPO)


@pytest.hookimpl(tryfirst=True)  # before `-m` deselects by the markers added here
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Put the users of the shared build and cluster in one xdist group. xdist hands out the
    largest group first (its default `--loadscope-reorder`), so one worker starts the smoke build
    at once and runs its tests in order, while the other runs everything else. Every user of
    the smoke build is marked `smoke`, so that `-m "not smoke"` runs the rest without starting
    the build (a test file need not mark its smoke tests by hand)."""
    for item in items:
        if any(name in item.fixturenames for name in SERIAL_FIXTURES):
            item.add_marker(pytest.mark.xdist_group("serial"))
        if "smoke" in item.fixturenames:
            item.add_marker(pytest.mark.smoke)


def in_xdist_worker() -> bool:
    return "PYTEST_XDIST_WORKER" in os.environ


def shared_temp(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The folder every xdist worker of this session sees (a single process's base temp)."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if in_xdist_worker() else base


SMOKE_DONE = "smoke-build.done"
WORKFLOW_TESTS = Path(__file__).parent / "workflow"


@pytest.fixture(scope="session")
def smoke_wanted(request: pytest.FixtureRequest) -> bool:
    """Whether a collected test uses the smoke build (looked up once per session)."""
    return any("smoke" in item.fixturenames for item in request.session.items)


@pytest.fixture(scope="session", autouse=True)
def smoke_build(
    smoke_wanted: bool, tmp_path_factory: pytest.TempPathFactory
) -> Iterator[SmokeBuild | None]:
    """In a single-process session, starts the smoke build with the session when a collected
    test needs it, so that it runs beside the unit tests before the first smoke test (both took
    14.0 min together on 2 cores, 15.5 one after the other). Under xdist every worker collects
    every test, so this would start one build per worker: there `smoke` starts it, on the one
    worker that runs the serial group, and the other worker's tests run beside it."""
    if not smoke_wanted or in_xdist_worker():
        yield None
        return
    build = start_smoke_build(tmp_path_factory)
    yield build
    build.stop()


@pytest.fixture(scope="session")
def smoke(
    smoke_build: SmokeBuild | None, tmp_path_factory: pytest.TempPathFactory
) -> Iterator[Workflow]:
    """The smoke-scale DAG, built once per session (started by `smoke_build`, or here)."""
    build = smoke_build or start_smoke_build(tmp_path_factory)
    try:
        yield build.wait()
    finally:
        if smoke_build is None:
            build.stop()


# Once the smoke build is under way, the other xdist worker's tests run at this niceness: the
# build and then the smoke tests, one after another, are the longest chain of the session, so
# they get the cores first, and the other tests take what they leave. Niceness orders CPU time
# only.
OTHER_TESTS_NICENESS = 10


@pytest.fixture(autouse=True)
def the_smoke_build_goes_first(
    request: pytest.FixtureRequest, smoke_wanted: bool, tmp_path_factory: pytest.TempPathFactory
) -> None:
    """Under xdist, the smoke build and the smoke tests have the CPU first. A test of the other
    worker that starts while the build runs lowers that worker's priority for the rest of the
    session (a process cannot raise it again), so its DAG tests also yield to the smoke tests.
    A DAG test with a build of its own (tests/workflow, no `smoke`), or another test marked
    `after_smoke_build` (a fresh venv's install), starts once the build has ended: they are
    CPU-bound, and after the build they fill the core that the smoke tests, one after another
    on the other worker, leave idle."""
    if not in_xdist_worker() or any(n in request.fixturenames for n in SERIAL_FIXTURES):
        return  # one process runs in order; the serial group is the build's own worker
    if not smoke_wanted:
        return  # no smoke test selected: no build to wait for
    done = shared_temp(tmp_path_factory) / SMOKE_DONE
    niceness = os.nice(0)  # an increment of 0 reads it
    if not done.exists() and niceness < OTHER_TESTS_NICENESS:
        os.nice(OTHER_TESTS_NICENESS - niceness)
    heavy = request.node.get_closest_marker("after_smoke_build") is not None
    if not (heavy or request.node.path.is_relative_to(WORKFLOW_TESTS)):
        return
    deadline = time.monotonic() + 3600  # a worker that died mid-build must not hang the rest
    while not done.exists() and time.monotonic() < deadline:
        time.sleep(1.0)


# -- a local HTTP server ------------------------------------------------------------------------
@dataclass
class Served:
    """What the test server serves at one path, and how it misbehaves."""

    data: bytes
    drop_after: int | None = None  # close the connection after this many body bytes, once
    ranges: bool = True  # honour Range requests
    status: int = 200


class LocalServer:
    """ThreadingHTTPServer on 127.0.0.1 with per-path behaviour and a log of requests."""

    def __init__(self) -> None:
        self.files: dict[str, Served] = {}
        self.requests: list[tuple[str, str | None]] = []  # (path, Range header)
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args: object) -> None:
                pass

            def do_GET(self) -> None:
                outer.requests.append((self.path, self.headers.get("Range")))
                served = outer.files.get(self.path)
                if served is None or served.status != 200:
                    self.send_error(served.status if served else 404)
                    return
                start = 0
                rng = self.headers.get("Range")
                if rng and served.ranges:
                    start = int(rng.removeprefix("bytes=").split("-")[0])
                    self.send_response(206)
                    self.send_header(
                        "Content-Range", f"bytes {start}-{len(served.data) - 1}/{len(served.data)}"
                    )
                else:
                    self.send_response(200)
                body = served.data[start:]
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                if served.drop_after is not None:
                    cut = served.drop_after
                    served.drop_after = None
                    self.wfile.write(body[:cut])
                    self.wfile.flush()
                    self.close_connection = True
                    self.connection.shutdown(2)
                    return
                self.wfile.write(body)

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    def url(self, path: str) -> str:
        return f"http://127.0.0.1:{self.httpd.server_address[1]}{path}"


@pytest.fixture
def http_server() -> Iterator[LocalServer]:
    server = LocalServer()
    server.thread.start()
    try:
        yield server
    finally:
        server.httpd.shutdown()
        server.httpd.server_close()


# -- a single-node SLURM cluster on 127.0.0.1 ---------------------------------------------------
@dataclass
class SlurmCluster:
    """The cluster `.ci/slurm-cluster.sh` started: its state folder (with the private slurm.conf
    every daemon and client reads) and job-completion log."""

    state: Path
    system_config_before: dict[str, tuple] = field(default_factory=dict)  # `tree_state()`

    @property
    def conf(self) -> Path:
        return self.state / "slurm.conf"

    def daemons(self) -> dict[str, list[str]]:
        """Each daemon's command line, from its pid file (slurmctld, slurmd, munged)."""
        lines = {}
        for daemon in ("slurmctld", "slurmd", "munged"):
            pid = (self.state / f"{daemon}.pid").read_text().split()[0]
            lines[daemon] = Path(f"/proc/{pid}/cmdline").read_bytes().decode().split("\0")[:-1]
        return lines

    def finished(self) -> dict[str, dict[str, str]]:
        """SLURM job id -> the fields slurmctld logged when the job ended (JobState, times...)."""
        log = self.state / "jobcomp.txt"
        jobs = {}
        for line in log.read_text().splitlines() if log.exists() else []:
            fields = dict(f.split("=", 1) for f in line.split() if "=" in f)
            jobs[fields["JobId"]] = fields
        return jobs


SYSTEM_CONFIG = (Path("/etc/slurm"), Path("/etc/munge"))


def tree_state(roots: tuple[Path, ...] = SYSTEM_CONFIG) -> dict[str, tuple]:
    """Every path under `roots` with its type, size, mode and mtime (absent roots: nothing)."""
    state = {}
    for root in roots:
        for path in [root, *root.rglob("*")] if root.exists() else []:
            info = path.lstat()
            state[str(path)] = (info.st_mode, info.st_size, info.st_mtime_ns)
    return state


@pytest.fixture(scope="session")
def slurm_cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[SlurmCluster]:
    """slurmctld + slurmd + munged for the session (8 CPUs declared on this machine's cores, so
    jobs overlap as on a cluster), stopped afterwards; the session's SLURM clients (sbatch,
    squeue, Snakemake's executor, and the jobs they submit) read its private config through
    SLURM_CONF. `make test` installs the packages; without root the daemons cannot start, and
    the SLURM tests are skipped saying so."""
    if os.geteuid() != 0:
        pytest.skip("the SLURM tests start slurmd and munged, which need root (CI runs as root)")
    script = REPO / ".ci" / "slurm-cluster.sh"
    state = tmp_path_factory.mktemp("slurm")
    before = tree_state()
    proc = subprocess.run([str(script), "start", str(state), "8"], capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.fail(f"{script} start failed:\n{proc.stdout}\n{proc.stderr}")
    # the clients' environment: the private config, and the srun that finds it (the script's
    # `env`; Snakemake's job step drops SLURM_CONF before its srun)
    previous = {key: os.environ.get(key) for key in ("SLURM_CONF", "PATH")}
    os.environ["SLURM_CONF"] = str(state / "slurm.conf")
    os.environ["PATH"] = f"{state / 'bin'}{os.pathsep}{os.environ['PATH']}"
    try:
        yield SlurmCluster(state, before)
    finally:
        subprocess.run([str(script), "stop", str(state)], capture_output=True, text=True)
        for key, value in previous.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
