"""Helpers for the parity tests: the documented seeded weight recipe of the reference data."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import torch
from torch import nn

DATA = Path(__file__).resolve().parents[1] / "data" / "parity"


def load(name: str) -> np.lib.npyio.NpzFile:
    return np.load(DATA / f"{name}.npz", allow_pickle=False)


def recipe(module: nn.Module, seed: int) -> dict[str, torch.Tensor]:
    """Sorted keys, one generator: 1-D weights 1 + 0.02 r, LayerScale gammas 0.1 + 0.02 r, else 0.02 r."""
    state = module.state_dict()
    gen = torch.Generator().manual_seed(seed)
    weights = {}
    for key in sorted(state):
        r = torch.randn(state[key].shape, generator=gen)
        if key.endswith("weight") and state[key].ndim == 1:
            weights[key] = 1 + 0.02 * r
        elif "ls1.gamma" in key or "ls2.gamma" in key:
            weights[key] = 0.1 + 0.02 * r
        else:
            weights[key] = 0.02 * r
    module.load_state_dict(weights, strict=True)
    return weights


def check_recipe(weights: dict[str, torch.Tensor], npz: np.lib.npyio.NpzFile, prefix: str) -> None:
    keys = json.loads(str(npz[f"{prefix}keys" if prefix == "" else f"{prefix}_keys"]))
    assert sorted(weights) == sorted(keys)
    sums = np.array([weights[k].double().sum().item() for k in sorted(weights)])
    np.testing.assert_allclose(
        sums, npz["param_sums" if prefix == "" else f"{prefix}_param_sums"], rtol=0, atol=1e-9
    )
