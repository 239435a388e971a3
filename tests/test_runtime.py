"""Job-wide runtime settings: named random streams and the torch device check."""

from __future__ import annotations

import os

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
