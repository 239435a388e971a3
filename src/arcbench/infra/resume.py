"""Work a long job had finished when it was stopped, kept for its rerun.

A closed-loop study at paper scale is one job that runs for hours (MetaWorld's masking study:
384 episodes, about 4.4 h on one core of the 2-core machine), longer than a session, a SLURM
time limit or a laptop's battery. Snakemake reruns a stopped job from its start, so without this
every stop lost all of it. A job keeps each finished unit (an episode) in the store under
`resume/<identity>/`, where the identity hashes the rule, wildcards, params (the code
fingerprint is one) and the SHA-256 of every input: only a rerun of the very same job finds them.
Each unit is written atomically, so a kill mid-write leaves nothing half-made, and the folder is
removed when the job succeeds.

What makes this sound is the caller's: a resumed unit must be the bytes a fresh run would
compute, so units must not depend on each other's execution (an episode restores its simulator's
full state and seeds its noise by seed, episode and plan). The study's tests check a resumed run
against an uninterrupted one byte for byte. A unit that cannot be read is recomputed, and the
log says so.
"""

from __future__ import annotations

import encodings.cp437  # noqa: F401 - see below
import hashlib
import io
import json
import shutil
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from arcbench.infra.atomicio import atomic_write_bytes
from arcbench.infra.store import sha256_file

FOLDER = "resume"
T = TypeVar("T")
# Reading a unit back makes zipfile load the cp437 codec (member names), so a resumed job would
# open one interpreter file that a fresh one does not, and the trace's count of them, which the
# leakage report shows, would differ. Imported here, both runs open the same files.


def identity(
    rule: str, wildcards: dict[str, str], params: dict[str, Any], inputs: list[str]
) -> str:
    """The job's identity: what it computes from (its inputs' bytes) and how (rule, wildcards,
    params with the code fingerprint). Two jobs share it only if they compute the same thing."""
    described = {
        "rule": rule,
        "wildcards": wildcards,
        "params": params,
        "inputs": [[path, sha256_file(path)] for path in inputs],
    }
    text = json.dumps(described, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


class Resume:
    """The finished units of one job: arrays by unit name, one `.npz` each."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder

    def _file(self, unit: str) -> Path:
        if not unit or "/" in unit or unit.startswith("."):
            raise ValueError(f"unit name {unit!r}: expected a plain file name")
        return self.folder / f"{unit}.npz"

    def load(self, unit: str) -> dict[str, np.ndarray] | None:
        """A unit kept by an earlier run of this job, or None (never kept, or unreadable)."""
        path = self._file(unit)
        if not path.is_file():
            return None
        try:
            with np.load(path, allow_pickle=False) as kept:
                return {name: kept[name] for name in kept.files}
        except (OSError, ValueError, zipfile.BadZipFile) as error:
            print(f"resume: {path} is unreadable ({error}); computing unit {unit} again")
            return None

    def save(self, unit: str, arrays: dict[str, np.ndarray]) -> None:
        buffer = io.BytesIO()
        np.savez(buffer, **arrays)
        atomic_write_bytes(self._file(unit), buffer.getvalue())

    def kept(self) -> int:
        return len(list(self.folder.glob("*.npz"))) if self.folder.is_dir() else 0

    def clear(self) -> None:
        """Called when the job succeeded: its outputs now hold the work."""
        shutil.rmtree(self.folder, ignore_errors=True)


def kept_or_run(
    resume: Resume | None,
    unit: str,
    to_arrays: Callable[[T], dict[str, np.ndarray]],
    from_arrays: Callable[[dict[str, np.ndarray]], T],
    run: Callable[..., T],
    *args: Any,
) -> T:
    """The unit an earlier, stopped run of the job kept, else `run(*args)`, kept as soon as it
    ends: the one step every resumable job (closed-loop studies, gap planners, the diagnosis)
    takes per unit, so that the kept and the computed path are the same code for all of them."""
    kept = resume.load(unit) if resume is not None else None
    if kept is not None:
        return from_arrays(kept)
    value = run(*args)
    if resume is not None:
        resume.save(unit, to_arrays(value))
    return value
