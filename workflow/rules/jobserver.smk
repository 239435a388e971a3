# The job server (config `job_server`; arcbench.infra.jobserver): started for a local run once
# its DAG is built - not for a dry run, nor in the jobs a cluster executor spawns (they run with
# --no-hooks) - and stopped when the run ends; it also ends with this process if that dies.
import os

from arcbench.infra.jobserver import ADDRESS_ENV as JOB_SERVER_ADDRESS
from arcbench.infra.jobserver import start as start_job_server

JOB_SERVERS = []


onstart:
    if config["job_server"] and workflow.local_exec:
        JOB_SERVERS.append(start_job_server(Path("logs/job_server.log")))
    else:  # and no server of an enclosing run, whose address this process may have inherited
        os.environ.pop(JOB_SERVER_ADDRESS, None)


onsuccess:
    for server in JOB_SERVERS:
        server.stop()


onerror:
    for server in JOB_SERVERS:
        server.stop()
