"""What each rule of a finished run cost: wall time, CPU time and peak memory per rule.

Timings never enter a DAG artifact (a rebuild must give the same bytes), so they are read after
the fact from what the run left: the run records in the store (every job's body, start to end)
and the `benchmark:` files Snakemake writes for the rules that have one (CPU seconds and peak
resident memory of the job's process tree), or for a job the job server forked, its record's
own measurements. `arcbench timings` prints them; `arcbench estimate` scales the same jobs to
another scale.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

from arcbench.infra.records import Records


@dataclass(frozen=True)
class Job:
    """One finished job of a run: its record's wall seconds and, where the rule has a
    benchmark file, its CPU seconds and peak memory."""

    rule: str
    wildcards: dict[str, str]
    seconds: float
    max_rss_mb: float | None
    cpu_s: float | None = None


@dataclass(frozen=True)
class RuleTiming:
    """One rule's jobs summed (CPU over the jobs that have a benchmark file)."""

    rule: str
    jobs: int
    wall_s: float
    longest_s: float
    cpu_s: float | None
    max_rss_mb: float | None

    def as_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


def _seconds(record: dict[str, Any]) -> float:
    start, end = (datetime.fromisoformat(record[k]) for k in ("start", "end"))
    return (end - start).total_seconds()


def _benchmark(workdir: Path, rule: str, wildcards: dict[str, str]) -> dict[str, float] | None:
    """The job's benchmark row (max_rss MB, cpu_time s; the largest over repeats):
    `benchmarks/<rule>/` then its wildcard values as path parts, a value possibly after a word
    (`ep<N>` for an epoch count, `seed<N>` for an episode seed; `all` for a job without
    wildcards)."""
    folder = workdir / "benchmarks" / rule
    wanted = set(wildcards.values()) or {"all"}

    def value(part: str) -> str:
        bare = part.lstrip("abcdefghijklmnopqrstuvwxyz_")
        return bare if part not in wanted and bare in wanted else part

    for tsv in sorted(folder.rglob("*.tsv")) if folder.is_dir() else []:
        parts = [p.removesuffix(".tsv") for p in tsv.relative_to(folder).parts]
        if {value(p) for p in parts} == wanted:
            with open(tsv) as handle:
                rows = list(csv.DictReader(handle, delimiter="\t"))
            if not rows:
                return None
            found = {"max_rss": max(float(r["max_rss"]) for r in rows)}
            if all(r.get("cpu_time") not in (None, "", "NA") for r in rows):
                found["cpu_time"] = max(float(r["cpu_time"]) for r in rows)
            return found
    return None


def _measured(record: dict[str, Any]) -> dict[str, float] | None:
    """A job the job server forked is not in its benchmark file's process tree (the file
    measures the short-lived process that handed the job over); its record's own process
    measurements stand in (`arcbench.infra.job.process_usage`)."""
    process = record.get("process") or {}
    if not process.get("job_server"):
        return None
    return {"max_rss": process["max_rss_mb"], "cpu_time": process["cpu_s"]}


def measured_jobs(records: Records, workdir: Path) -> list[Job]:
    """The latest record of every job in the store, with its benchmark's CPU time and peak
    memory where it has one."""
    jobs = []
    for pointer in sorted(records.runs_dir.glob("*/*.json")):
        record = records.load(json.loads(pointer.read_text())["record"])
        wildcards = {k: str(v) for k, v in record["wildcards"].items()}
        bench = _measured(record) or _benchmark(workdir, record["rule"], wildcards) or {}
        jobs.append(
            Job(
                record["rule"],
                wildcards,
                _seconds(record),
                bench.get("max_rss"),
                bench.get("cpu_time"),
            )
        )
    return jobs


def by_rule(jobs: list[Job]) -> dict[str, list[Job]]:
    """The jobs grouped by rule, rules sorted by name."""
    groups: dict[str, list[Job]] = {}
    for job in jobs:
        groups.setdefault(job.rule, []).append(job)
    return dict(sorted(groups.items()))


def rule_timings(jobs: list[Job]) -> list[RuleTiming]:
    """Per rule, most wall time first."""
    rows = []
    for rule, group in by_rule(jobs).items():
        cpu = [j.cpu_s for j in group if j.cpu_s is not None]
        rss = [j.max_rss_mb for j in group if j.max_rss_mb is not None]
        rows.append(
            RuleTiming(
                rule,
                len(group),
                sum(j.seconds for j in group),
                max(j.seconds for j in group),
                sum(cpu) if cpu else None,
                max(rss) if rss else None,
            )
        )
    return sorted(rows, key=lambda r: (-r.wall_s, r.rule))


def format_timings(rows: list[RuleTiming]) -> str:
    """A plain-text table with a total row (wall summed one job at a time, as on one core)."""

    def cell(value: float | None, width: int) -> str:
        return f"{value:>{width}.1f}" if value is not None else f"{'-':>{width}}"

    lines = [f"{'rule':<30} {'jobs':>5} {'wall s':>9} {'longest s':>9} {'CPU s':>9} {'peak MB':>8}"]
    for r in rows:
        lines.append(
            f"{r.rule:<30} {r.jobs:>5} {r.wall_s:>9.1f} {r.longest_s:>9.1f} "
            f"{cell(r.cpu_s, 9)} {cell(r.max_rss_mb, 8)}"
        )
    cpu = [r.cpu_s for r in rows if r.cpu_s is not None]
    rss = [r.max_rss_mb for r in rows if r.max_rss_mb is not None]
    lines.append(
        f"{'all':<30} {sum(r.jobs for r in rows):>5} {sum(r.wall_s for r in rows):>9.1f} "
        f"{max((r.longest_s for r in rows), default=0.0):>9.1f} "
        f"{cell(sum(cpu) if cpu else None, 9)} {cell(max(rss) if rss else None, 8)}"
    )
    return "\n".join(lines)
