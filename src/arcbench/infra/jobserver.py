"""Warm interpreters that start the workflow's jobs by fork.

Snakemake starts every `script:` job in a fresh interpreter. At smoke scale most job bodies take
a second or two, while the imports before them (torch, pandas, scipy, scikit-learn) take two to
four: most of a smoke build's CPU is start-up. A job server imports those modules once; a job's
script calls `delegate(snakemake)` first, which hands the job's argv, working directory,
environment and standard streams to the server and exits with the status of the forked child
that ran the script. A fork of the warm interpreter costs milliseconds (the `make bench` rows
`no-op job with an episode job's imports`).

What the child runs is the same script, on the same inputs, with the same thread settings
(`arcbench.runtime.configure_threads` sets them at run time, through threadpoolctl and torch),
so its outputs are the bytes a fresh process writes. What differs is handled:

- **Which modules a job imported.** A run record says how torch ran in the job, and only when
  the job imported it (`arcbench.infra.job.torch_state`). In a child, torch is loaded whether or
  not the job imports it; `job_imported` answers from the imports the job's code makes.
- **Who owns the process.** The child dies with its job's process (Snakemake kills that one),
  and the server dies with the `snakemake` that started it.
- **Tracing.** A traced job must run under strace with `--seccomp-bpf`, which strace applies
  only to processes it starts, not to one it attaches to (`-p`). So traced jobs go to a second
  server, started under strace with process creation traced as well; each of its children
  finds its own opens in the one trace by its process tree (`arcbench.infra.tracing`).

Without a server (a SLURM node, config `job_server: false`) `delegate` returns and the job runs
where it was started.
"""

from __future__ import annotations

import atexit
import builtins
import contextlib
import ctypes
import json
import os
import runpy
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ADDRESS_ENV = "ARCBENCH_JOB_SERVER"  # the server's socket (abstract namespace), for the jobs
TRACED_ADDRESS_ENV = "ARCBENCH_TRACED_JOB_SERVER"  # the traced server's, for the traced jobs
CHILD_ENV = "ARCBENCH_JOB_SERVER_CHILD"  # set in a forked child: delegate() runs it here
# The third-party modules most jobs import before their bodies. Not the simulators: MuJoCo
# picks its GL backend from the environment at import, and the envs set it themselves.
PRELOADED = (
    "numpy",
    "pyarrow.parquet",
    "pandas",
    "scipy.stats",
    "statsmodels.api",
    "sklearn.ensemble",
    "torch",
    "tqdm",
    "snakemake.script",
)
_PR_SET_PDEATHSIG = 1
_READY_S = 60.0  # to start an interpreter and listen (the imports come after)
_STOP_S = 60.0  # for a terminated server (a traced one: its strace, which detaches) to exit
_HEADER = struct.Struct("!I")
_STATUS = struct.Struct("!i")
_imported: set[str] | None = None  # in a child: top-level modules the job's code imported


def job_imported(name: str) -> bool:
    """Whether this job imported top-level module `name`: in a fresh process, whether it is
    loaded; in a server's child, whether the job's own code imported it (the server preloads
    some modules for every job)."""
    if _imported is None:
        return name in sys.modules
    return name in _imported


def served() -> bool:
    """Whether this process is a job server's child (a forked job), not a fresh interpreter."""
    return _imported is not None


def delegate(smk: Any) -> None:
    """Run this job in a server, if there is one, and exit with its status; else return.

    The first statement of an untraced rule's script; a traced rule's calls it through
    `arcbench.infra.job.trace_before_imports`, and goes only to a traced server."""
    traced = bool(dict(smk.params.items()).get("trace"))
    address = os.environ.get(TRACED_ADDRESS_ENV if traced else ADDRESS_ENV)
    if not address or os.environ.get(CHILD_ENV):
        return
    if not os.path.isfile(sys.argv[0]):
        return  # not a script file (`python -c`): nothing the server could run
    conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        conn.connect("\0" + address)
    except OSError:
        conn.close()
        return  # the server is gone: run here
    request = json.dumps({"argv": sys.orig_argv[1:], "cwd": os.getcwd(), "env": dict(os.environ)})
    data = request.encode()
    try:
        socket.send_fds(conn, [_HEADER.pack(len(data)) + data], [0, 1, 2])
        child = _STATUS.unpack(_receive(conn, _STATUS.size))[0]
    except (EOFError, OSError):
        conn.close()
        return  # the server closed before it forked the job (it stopped): nothing ran; run here
    forwarded: list[int] = []

    def forward(signum: int, _frame: Any) -> None:
        forwarded.append(signum)
        os.kill(child, signum)

    for signum in (signal.SIGINT, signal.SIGTERM):  # Snakemake stops a job by signalling it
        signal.signal(signum, forward)
    try:
        status = _STATUS.unpack(_receive(conn, _STATUS.size))[0]
    except (EOFError, OSError):
        if forwarded:  # the signal ended the child: end this process by it too, as a job would
            signal.signal(forwarded[-1], signal.SIG_DFL)
            os.kill(os.getpid(), forwarded[-1])
        status = 1  # the child died without a status (killed, or a crash)
    os._exit(status)


def serve(address: str, traced: bool = False) -> None:
    """The server's loop: listen, import PRELOADED, then fork one child per job request.

    It listens before it imports, so that `start` returns at once and the first jobs wait in
    the queue for the imports (seconds) instead of running without the server. A traced
    server runs under strace (`start`): each child is told where its part of the trace begins."""
    trace = os.environ[_tracing().TRACE_ENV] if traced else None
    if traced:  # its parent is strace, which dies with snakemake (`start`); so must it
        _die_with_parent()
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind("\0" + address)
    listener.listen(256)
    began = time.monotonic()
    for module in PRELOADED:
        __import__(module)
    print(f"imported {', '.join(PRELOADED)} in {time.monotonic() - began:.1f} s", flush=True)
    signal.signal(signal.SIGCHLD, signal.SIG_IGN)  # children are reaped by the kernel
    while True:
        conn, _ = listener.accept()
        try:
            request, fds = _request(conn)
        except (EOFError, OSError, ValueError):
            conn.close()
            continue
        sys.stdout.flush()  # nothing of the server's own output may reach a job's streams
        sys.stderr.flush()
        # the trace before the fork holds nothing of the child's (strace writes a call's line
        # once the call has been made)
        offset = os.path.getsize(trace) if trace is not None else 0
        child = os.fork()
        if child == 0:
            listener.close()
            if trace is not None:
                tracing = _tracing()
                request["env"][tracing.TRACE_ENV] = trace
                request["env"][tracing.TRACE_ROOT_ENV] = f"{os.getpid()}:{offset}"
            _child(conn, request, fds)  # never returns
        print(f"job {Path(request['argv'][0]).name}: pid {child}", flush=True)
        for fd in fds:
            os.close(fd)
        conn.close()


def _request(conn: socket.socket) -> tuple[dict[str, Any], list[int]]:
    data, fds, _flags, _address = socket.recv_fds(conn, 1 << 16, 3)
    if len(fds) != 3 or len(data) < _HEADER.size:
        raise ValueError("a job request carries its header and three standard streams")
    size = _HEADER.unpack(data[: _HEADER.size])[0]
    body = data[_HEADER.size :]
    if len(body) < size:
        body += _receive(conn, size - len(body))
    return json.loads(body), fds


def _receive(conn: socket.socket, size: int) -> bytes:
    data = b""
    while len(data) < size:
        chunk = conn.recv(size - len(data))
        if not chunk:
            raise EOFError("the other end closed the job's connection")
        data += chunk
    return data


def _child(conn: socket.socket, request: dict[str, Any], fds: list[int]) -> None:
    """Become the job: its streams, directory, environment and argv, then its script."""
    global _imported
    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    for target, fd in enumerate(fds):
        os.dup2(fd, target)
        os.close(fd)
    os.chdir(request["cwd"])
    os.environ.clear()
    os.environ.update(request["env"])
    os.environ[CHILD_ENV] = "1"
    sys.argv = list(request["argv"])
    conn.sendall(_STATUS.pack(os.getpid()))
    # the job's process is gone (killed by Snakemake): so is the job
    threading.Thread(target=_die_with_client, args=(conn,), daemon=True).start()
    _imported = set()
    original = builtins.__import__

    def noting(name: str, globals=None, locals=None, fromlist=(), level=0):
        if level == 0:
            _imported.add(name.partition(".")[0])
        return original(name, globals, locals, fromlist, level)

    builtins.__import__ = noting
    status = 0
    try:
        runpy.run_path(sys.argv[0], run_name="__main__")
    except SystemExit as stop:
        status = stop.code if isinstance(stop.code, int) else int(stop.code is not None)
    except BaseException:
        traceback.print_exc()
        status = 1
    atexit._run_exitfuncs()  # what a fresh interpreter runs at exit; os._exit would skip it
    with contextlib.suppress(OSError):
        sys.stdout.flush()
        sys.stderr.flush()
        conn.sendall(_STATUS.pack(status))
    os._exit(status)


def _die_with_client(conn: socket.socket) -> None:
    with contextlib.suppress(OSError):
        while conn.recv(1):
            pass
    os.kill(os.getpid(), signal.SIGKILL)


def _tracing() -> Any:
    """arcbench.infra.tracing, imported where a traced server needs it: not in `delegate`,
    which every job runs before its own imports."""
    from arcbench.infra import tracing

    return tracing


@dataclass
class Server:
    """A running job server, the address its jobs reach it at, its log and (traced) trace."""

    process: subprocess.Popen[bytes]
    address: str
    log: Path
    trace: Path | None = None

    def stop(self) -> None:
        """Stop it (a traced server goes with its strace) and remove its trace."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=_STOP_S)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        if self.trace is not None:
            self.trace.unlink(missing_ok=True)


def _die_with_parent() -> None:
    ctypes.CDLL(None).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


def start(log: Path, traced: bool = False) -> Server:
    """Start a server for this process's jobs, once it listens: its address in ADDRESS_ENV,
    or for a traced server, which runs under strace for the traced jobs, TRACED_ADDRESS_ENV.
    (A traced server needs strace: without it, `TracingUnavailable` says so.)"""
    address = f"arcbench-job-server-{os.getpid()}-{os.urandom(4).hex()}"
    # this module by its name (not `-m`, which would run a second copy as __main__, whose
    # `_imported` the jobs' `job_imported` would not see)
    command = [sys.executable, "-c", f"from {__name__} import serve; serve({address!r}, {traced})"]
    env, trace = dict(os.environ), None
    if traced:
        tracing = _tracing()
        strace, trace = tracing.strace_command("arcbench-server-", tracing.SERVER_SYSCALLS, True)
        command = [*strace, *command]
        env[tracing.TRACE_ENV] = str(trace)
    log.parent.mkdir(parents=True, exist_ok=True)
    with log.open("wb") as out:
        process = subprocess.Popen(
            command,
            stdin=subprocess.DEVNULL,
            stdout=out,
            stderr=subprocess.STDOUT,
            env=env,
            preexec_fn=_die_with_parent,  # strace too: it would outlive its snakemake
        )
    deadline = time.monotonic() + _READY_S
    while True:
        probe = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            probe.connect("\0" + address)
            break
        except OSError:
            if process.poll() is not None or time.monotonic() > deadline:
                process.kill()
                if trace is not None:
                    trace.unlink(missing_ok=True)
                raise RuntimeError(f"the job server did not start; see {log}") from None
            time.sleep(0.05)
        finally:
            probe.close()
    os.environ[TRACED_ADDRESS_ENV if traced else ADDRESS_ENV] = address
    return Server(process, address, log, trace)
