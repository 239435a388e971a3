"""Job-wide runtime settings: named random streams and the torch device check."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
import torch

from arcbench.infra.errors import ConfigError
from arcbench.runtime import configure_torch, rng


def test_streams_are_reproducible_and_independent() -> None:
    a = rng(7, "pool", "wall").random(4)
    assert np.array_equal(a, rng(7, "pool", "wall").random(4))
    assert not np.array_equal(a, rng(7, "pool", "pusht").random(4))
    assert not np.array_equal(a, rng(8, "pool", "wall").random(4))


@pytest.mark.skipif(torch.cuda.is_available(), reason="needs a machine without CUDA")
def test_cuda_without_a_gpu_names_the_config_key() -> None:
    threads = torch.get_num_threads()
    with pytest.raises(ConfigError, match=r"config key 'device': expected a usable CUDA device"):
        configure_torch(threads, "cuda")


def test_cpu_sets_deterministic_torch() -> None:
    threads = torch.get_num_threads()
    configure_torch(threads, "cpu")
    assert torch.are_deterministic_algorithms_enabled()
    assert os.environ["CUBLAS_WORKSPACE_CONFIG"] == ":4096:8"


def test_deterministic_torch_does_not_load_the_compiler() -> None:
    """The public switch imports torch._inductor and with it torch._dynamo (seconds per job);
    ours sets the same deterministic mode without them, in a fresh process."""
    code = (
        "import sys, torch; from arcbench.runtime import configure_torch; configure_torch(1); "
        "print(torch.are_deterministic_algorithms_enabled(), 'torch._dynamo' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["True", "False"]


def test_a_loaded_compiler_gets_the_deterministic_flag() -> None:
    import torch._inductor.config as inductor

    inductor.deterministic = False
    configure_torch(torch.get_num_threads(), "cpu")
    assert inductor.deterministic is True
