"""Thread and randomness settings shared by every job, so reruns give byte-identical artifacts.

Floating-point reductions depend on how work is split across threads, so the thread count is part
of the result: it comes from the rule's `threads` (config), never from the machine.
"""

from __future__ import annotations

import hashlib
import os
import sys

import numpy as np

from arcbench.infra.errors import ConfigError
from arcbench.infra.jobserver import job_imported

THREAD_ENV_VARS = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
    "NUMEXPR_NUM_THREADS",
)


def configure_threads(threads: int) -> None:
    """Cap BLAS/OpenMP pools (and torch, if the job imported it) at `threads`."""
    from threadpoolctl import threadpool_limits

    for var in THREAD_ENV_VARS:
        os.environ[var] = str(threads)
    threadpool_limits(limits=threads)
    if job_imported("torch"):  # not merely loaded: a job server's child has it for every job
        configure_torch(threads)


def configure_torch(threads: int, device: str = "cpu") -> None:
    """Deterministic torch on `threads` intra-op threads, on `device` (config key `device`).

    Deterministic mode on a GPU needs cuBLAS's fixed workspace, which must be set before CUDA
    starts; a `cuda` config on a machine without one stops here, by name, rather than deep in
    the first tensor move.
    """
    os.environ.setdefault("CUBLAS_WORKSPACE_CONFIG", ":4096:8")
    import torch

    if device == "cuda" and not torch.cuda.is_available():
        raise ConfigError(
            f"config key 'device': expected a usable CUDA device for 'cuda', but torch "
            f"{torch.__version__} sees none; set `device: cpu`"
        )
    torch.set_num_threads(threads)
    # torch.use_deterministic_algorithms(True) is this call plus setting torch._inductor's
    # `deterministic` flag, and that import pulls in torch._dynamo: 3.4 s of every torch job's
    # start here, for a compiler nothing in ARC-Bench uses. A plug-in that has loaded inductor
    # (to compile its model) gets the flag set as the public call would.
    torch._C._set_deterministic_algorithms(True, warn_only=False)
    inductor = sys.modules.get("torch._inductor.config")
    if inductor is not None:
        inductor.deterministic = True
    # Deterministic mode also NaN-fills every new tensor's memory, a debugging aid: 8.9% of a
    # predictor training step's CPU time (11,398 fills in 32 steps), and no result changes
    # without it (the trained weights are bit-identical; an op that read unset memory would
    # show up as nondeterminism, which the byte-identical rebuild tests catch).
    torch.utils.deterministic.fill_uninitialized_memory = False
    torch.set_flush_denormal(True)  # avoids 100x slow-downs when CEM samples concentrate


def rng(seed: int, *stream: int | str) -> np.random.Generator:
    """A generator for one named stream of one seed, independent of every other stream.

    Deriving streams from (seed, name) rather than drawing them in sequence means adding a new
    consumer never shifts the numbers an existing one sees.
    """
    words = [seed] + [_word(s) for s in stream]
    return np.random.default_rng(np.random.SeedSequence(words))


def _word(item: int | str) -> int:
    if isinstance(item, int):
        return item
    return int.from_bytes(hashlib.sha256(item.encode()).digest()[:8], "little")
