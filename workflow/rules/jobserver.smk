# The job servers (config `job_server`; arcbench.infra.jobserver), one for the untraced jobs and
# one under strace for the traced ones: started for a local run once its DAG is built - not for
# a dry run, nor in the jobs a cluster executor spawns (they run with --no-hooks) - and stopped
# when the run ends; they also end with this process if it dies.
import os
import shutil
from pathlib import Path

from arcbench.infra.jobserver import ADDRESS_ENV as JOB_SERVER_ADDRESS
from arcbench.infra.jobserver import TRACED_ADDRESS_ENV as TRACED_JOB_SERVER_ADDRESS
from arcbench.infra.jobserver import start as start_job_server

JOB_SERVERS = []


onstart:
    # no server of an enclosing run, whose address this process may have inherited
    for name in (JOB_SERVER_ADDRESS, TRACED_JOB_SERVER_ADDRESS):
        os.environ.pop(name, None)
    if config["job_server"] and workflow.local_exec:
        JOB_SERVERS.append(start_job_server(Path("logs/job_server.log")))
        if shutil.which(
            "strace"
        ):  # without it, the traced jobs stop and say so themselves
            log = Path("logs/job_server_traced.log")
            JOB_SERVERS.append(start_job_server(log, traced=True))


def stop_job_servers():
    for server in JOB_SERVERS:
        server.stop()


onsuccess:
    stop_job_servers()


onerror:
    stop_job_servers()
