"""`results/bench/bench.json`: one run of `make bench` as data - the host it ran on (CPU model,
cores, torch threads), the commit, and each benchmark's rate, raw limit, ratio and goal - so a
number quoted from a benchmark names the machine and code that produced it. Each entry point
(`python -m bench`, `bench.peer_cem` in its own venv) writes its own section of the file."""

from __future__ import annotations

import json
import os
import platform
import subprocess
from pathlib import Path
from typing import Any

Row = tuple[str, str, float, float, str]
PATH = Path("results/bench/bench.json")


def cpu_model() -> str:
    """The CPU's model name (/proc/cpuinfo on Linux, else what the platform reports)."""
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        for line in cpuinfo.read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return platform.processor() or platform.machine()


def commit() -> dict[str, Any]:
    """HEAD and whether the tree had uncommitted changes (None outside a git checkout)."""

    def git(*args: str) -> str | None:
        try:
            done = subprocess.run(["git", *args], capture_output=True, text=True, check=True)
        except (OSError, subprocess.CalledProcessError):
            return None
        return done.stdout.strip()

    head = git("rev-parse", "HEAD")
    status = git("status", "--porcelain", "--untracked-files=no")
    return {"head": head, "dirty": None if status is None else bool(status)}


def host() -> dict[str, Any]:
    import torch

    affinity = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    return {
        "cpu_model": cpu_model(),
        "cpu_count": os.cpu_count(),
        "cores_usable": len(affinity) if affinity is not None else os.cpu_count(),
        "torch_threads": torch.get_num_threads(),
        "torch": torch.__version__,
        "python": platform.python_version(),
        "platform": platform.platform(),
    }


def entries(rows: list[Row], goal_of: Any) -> list[dict[str, Any]]:
    """Each row as a record: the ratio ours / raw limit and its goal (None: a measurement)."""
    out = []
    for name, unit, ours, raw, note in rows:
        goal, ratio = goal_of(name), ours / raw
        out.append(
            {
                "benchmark": name,
                "unit": unit,
                "ours": ours,
                "raw_limit": raw,
                "ratio": ratio,
                "goal": goal,
                "met": None if goal is None else ratio >= goal,
                "note": note,
            }
        )
    return out


def save(section: str, rows: list[Row], goal_of: Any, path: Path = PATH) -> Path:
    """Write (or replace) `section` of the bench file with this run's host, commit and rows;
    the other sections are kept, each with the host and commit it was measured on."""
    path.parent.mkdir(parents=True, exist_ok=True)
    data = json.loads(path.read_text()) if path.is_file() else {}
    data[section] = {"host": host(), "commit": commit(), "rows": entries(rows, goal_of)}
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    tmp.replace(path)
    return path
