"""Per-job overhead: what one more job costs the workflow when its body does nothing.

A throwaway workflow of N no-op jobs, each a `script:` rule whose body is `arcbench.infra.job`'s
record and one empty output (what every rule of the DAG pays before its work), is run at
`--cores 1` for two values of N; the slope (seconds per job) excludes Snakemake's start and DAG
build, which a run pays once. A traced variant (`trace: True`, as the score jobs) adds strace's
re-execution. The throwaway workflow carries the workflow's own Snakemake defaults
(`profiles/default`: its job selector), so a job costs what it costs in the DAG. The raw limit
is one bare interpreter start (`python -c pass`): no job can cost less than the process it runs
in. Rows are in jobs/s, so the ratio is raw start / job cost.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.timing import best_rate

PROFILES = Path(__file__).resolve().parents[1] / "profiles"
SMALL, LARGE = 1, 9  # jobs per run; the slope between them is the per-job cost

SNAKEFILE = """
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

SCRIPT = """from arcbench.infra.job import job

with job(snakemake) as j:
    j.write_bytes(snakemake.output[0], b"")
"""


def _run(folder: Path, jobs: int, trace: bool) -> float:
    """Seconds of one Snakemake run of `jobs` no-op jobs on one core, from a clean folder."""
    work = folder / f"{'traced' if trace else 'plain'}-{jobs}"
    work.mkdir(parents=True)
    (work / "Snakefile").write_text(SNAKEFILE.format(jobs=jobs, trace=trace))
    (work / "noop.py").write_text(SCRIPT)
    shutil.copytree(PROFILES, work / "profiles")
    snakemake = Path(sys.executable).parent / "snakemake"
    command = [str(snakemake), "--cores", "1", "--quiet", "--config", f"store={work / 'store'}"]
    start = time.perf_counter()
    subprocess.run(command, cwd=work, check=True, capture_output=True)
    return time.perf_counter() - start


def _per_job(trace: bool) -> float:
    """Seconds per extra job: the slope between a SMALL and a LARGE run (best of two each)."""
    with tempfile.TemporaryDirectory() as tmp:
        small = min(_run(Path(tmp) / f"run{i}", SMALL, trace) for i in range(2))
        large = min(_run(Path(tmp) / f"run{i}", LARGE, trace) for i in range(2))
    return (large - small) / (LARGE - SMALL)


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
    return rows
