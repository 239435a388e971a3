"""Job logs: stdout and stderr of a job body, at the file-descriptor level, go to its log file.

Redirecting only `sys.stdout` would miss what C extensions (MuJoCo, pyarrow) and child processes
print; every rule logs to `logs/`, so a failure's traceback is there too.
"""

from __future__ import annotations

import contextlib
import os
import sys
import traceback
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def capture_log(log: str | None) -> Iterator[None]:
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
