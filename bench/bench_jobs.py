"""Per-job overhead: what one more job costs the workflow when its body does nothing.

A throwaway workflow of N no-op jobs, each a `script:` rule whose body is `arcbench.infra.job`'s
record and one empty output (what every rule of the DAG pays before its work), is run at
`--cores 1` for two values of N; the slope (seconds per job) excludes Snakemake's start and DAG
build, which a run pays once. A traced variant (`trace: True`, as the score jobs) adds strace's
re-execution. A third variant imports what a closed-loop episode job imports before its body
(torch, the simulators, the planner), against another raw limit: one fork of an interpreter that
has already imported them, the least a job could cost if a warm process started each job; a
fourth runs that variant through the workflow's job servers, which are such processes (its own
`jobserver.smk` hooks; `arcbench.infra.jobserver`, docs/performance.md). The throwaway workflow
carries the workflow's own Snakemake defaults (`profiles/default`: its job selector), so a job
costs what it costs in the DAG. The raw limit is one bare interpreter start (`python -c pass`):
no job can cost less than the process it runs in. Rows are in jobs/s, so the ratio is raw
start / job cost.
"""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.timing import best_rate

PROFILES = Path(__file__).resolve().parents[1] / "profiles"
SMALL, LARGE = 1, 9  # jobs per run; the slope between them is the per-job cost

SNAKEFILE = """{server}
rule all:
    input:
        expand("out/{{i}}.txt", i=range({jobs})),

rule noop:
    output:
        "out/{{i}}.txt",
    params:
        code="noop",
        trace={trace},
    script:
        "noop.py"
"""

# The workflow's own job server hooks, for the served variant (`--config job_server=True`).
SERVER_HOOKS = f'include: "{PROFILES.parent / "workflow/rules/jobserver.smk"}"\n'
DELEGATE = """from arcbench.infra.jobserver import delegate
delegate(snakemake)
"""
SCRIPT = """{delegate}from arcbench.infra.job import job
{imports}
with job(snakemake) as j:
    j.write_bytes(snakemake.output[0], b"")
"""
EPISODE_SCRIPT = Path(__file__).resolve().parents[1] / "workflow/scripts/closed_loop_episodes.py"


def _script_imports(script: Path) -> str:
    """The module-level import statements of a rule's script, read from the script itself."""
    tree = ast.parse(script.read_text())
    return "".join(
        ast.unparse(node) + "\n"
        for node in tree.body
        if isinstance(node, ast.Import | ast.ImportFrom)
    )


# What a closed-loop episode job imports before its body, with the simulators its envs load on
# first use.
JOB_IMPORTS = "import metaworld, mujoco, pymunk\n" + _script_imports(EPISODE_SCRIPT)
FORKS = 20
# Times FORKS forks of this warm interpreter; each child exits at once (`os._exit`).
FORK_TIMER = """import os, time
start = time.perf_counter()
for _ in range({forks}):
    pid = os.fork()
    if pid == 0:
        os._exit(0)
    os.waitpid(pid, 0)
print({forks} / (time.perf_counter() - start))
"""


def _run(folder: Path, jobs: int, trace: bool, imports: str, served: bool) -> float:
    """Seconds of one Snakemake run of `jobs` no-op jobs on one core, from a clean folder."""
    work = folder / f"{'traced' if trace else 'plain'}-{bool(imports)}-{served}-{jobs}"
    work.mkdir(parents=True)
    server = SERVER_HOOKS if served else ""
    (work / "Snakefile").write_text(SNAKEFILE.format(server=server, jobs=jobs, trace=trace))
    delegate = DELEGATE if served else ""
    (work / "noop.py").write_text(SCRIPT.format(delegate=delegate, imports=imports))
    shutil.copytree(PROFILES, work / "profiles")
    snakemake = Path(sys.executable).parent / "snakemake"
    config = [f"store={work / 'store'}", f"job_server={served}"]
    command = [str(snakemake), "--cores", "1", "--quiet", "--config", *config]
    start = time.perf_counter()
    subprocess.run(command, cwd=work, check=True, capture_output=True)
    return time.perf_counter() - start


def _per_job(trace: bool, imports: str = "", served: bool = False) -> float:
    """Seconds per extra job: the slope between a SMALL and a LARGE run (best of two each).
    The slope also leaves out the job server's start, which a run pays once."""
    with tempfile.TemporaryDirectory() as tmp:
        runs = {
            jobs: min(_run(Path(tmp) / f"run{i}", jobs, trace, imports, served) for i in range(2))
            for jobs in (SMALL, LARGE)
        }
    return (runs[LARGE] - runs[SMALL]) / (LARGE - SMALL)


def _warm_fork_rate() -> float:
    """Forks/s of an interpreter that has imported JOB_IMPORTS (best of three runs)."""
    code = JOB_IMPORTS + FORK_TIMER.format(forks=FORKS)
    command = [sys.executable, "-c", code]
    return max(
        float(subprocess.run(command, check=True, capture_output=True, text=True).stdout)
        for _ in range(3)
    )


def run() -> list[tuple[str, str, float, float, str]]:
    start = best_rate(1, lambda: subprocess.run([sys.executable, "-c", "pass"], check=True))
    rows = []
    for trace, label in ((False, "no-op job"), (True, "no-op job (traced)")):
        seconds = _per_job(trace)
        rows.append(
            (
                f"per-job overhead: {label}",
                "jobs/s",
                1.0 / seconds,
                start,
                f"{seconds:.2f} s per job vs {1.0 / start:.3f} s per interpreter start",
            )
        )
    fork = _warm_fork_rate()
    for served, label in ((False, ""), (True, ", through the job server")):
        seconds = _per_job(False, JOB_IMPORTS, served)
        rows.append(
            (
                f"per-job overhead: no-op job with an episode job's imports{label}",
                "jobs/s",
                1.0 / seconds,
                fork,
                f"{seconds:.2f} s per job vs {1.0 / fork:.3f} s per fork of a warm interpreter",
            )
        )
    return rows
