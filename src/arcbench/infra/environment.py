"""Facts about the software a job ran on, kept in its run record: package versions, git state,
the `environment.lock` hash, the machine and the time.

None of these change what a job computes; they let a reader of a record tell whether two
results were made by the same code and the same simulators.
"""

from __future__ import annotations

import datetime as dt
import os
import platform
import subprocess
from importlib import metadata
from pathlib import Path
from typing import Any

from arcbench.infra.store import sha256_file

REPO_ROOT = Path(__file__).resolve().parents[3]
KEY_PACKAGES = (
    "numpy",
    "torch",
    "mujoco",
    "metaworld",
    "pymunk",
    "gymnasium",
    "pyarrow",
    "scipy",
    "statsmodels",
    "scikit-learn",
    "pandas",
    "snakemake",
)


def package_versions() -> dict[str, str | None]:
    """Versions of the packages whose behaviour can change results (simulators included)."""
    versions: dict[str, str | None] = {}
    for name in KEY_PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def git_state(repo: Path = REPO_ROOT) -> dict[str, Any]:
    """Commit and dirty flag of the code that ran (None outside a git checkout)."""
    try:
        commit = subprocess.run(
            ["git", "-C", str(repo), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        status = subprocess.run(
            ["git", "-C", str(repo), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return {"commit": None, "dirty": None}
    return {"commit": commit, "dirty": bool(status.strip())}


def lock_hash(repo: Path = REPO_ROOT) -> str | None:
    """SHA-256 of the checkout's `environment.lock` (None where there is none)."""
    lock = repo / "environment.lock"
    return sha256_file(lock) if lock.is_file() else None


def now() -> str:
    """UTC time with milliseconds, as records store it."""
    return dt.datetime.now(dt.UTC).isoformat(timespec="milliseconds")


def execution_host() -> dict[str, str | None]:
    """Where the job ran: the node's name and, under SLURM, the scheduler's job id, so a
    cluster run's record leads to `sacct -j ID` and the job's SLURM log (None when local)."""
    return {"node": platform.node(), "slurm_job": os.environ.get("SLURM_JOB_ID")}
