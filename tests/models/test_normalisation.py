"""One normalisation for training and scoring: chunking, precision, and the world model's use."""

from __future__ import annotations

import numpy as np
import torch

from arcbench.models.normalisation import Normalisation, model_actions

STATS = {
    "action_mean": [0.5, -0.5] * 5,
    "action_std": [2.0, 4.0] * 5,
    "proprio_mean": [1.0, 2.0],
    "proprio_std": [0.5, 0.25],
    "frameskip": 5,
}


def test_chunks_concatenate_env_actions_frameskip_outer() -> None:
    actions = np.arange(2 * 10 * 2, dtype=float).reshape(2, 10, 2)
    chunks = model_actions(actions, 5)
    assert chunks.shape == (2, 2, 10)
    np.testing.assert_array_equal(chunks[0, 1], actions[0, 5:10].reshape(-1))


def test_float32_units_equal_a_torch_float32_computation() -> None:
    rng = np.random.default_rng(0)
    actions = rng.normal(size=(3, 10, 2))
    norm = Normalisation.from_stats(STATS)
    ours = norm.actions(actions, np.float32)
    chunks = torch.from_numpy(actions.astype(np.float32)).reshape(3, 2, 10)
    mean, std = (torch.tensor(STATS[k], dtype=torch.float32) for k in ("action_mean", "action_std"))
    np.testing.assert_array_equal(ours, ((chunks - mean) / std).numpy())
    assert norm.actions(actions).dtype == np.float64
    np.testing.assert_allclose(norm.proprio(np.array([[1.5, 2.5]])), [[1.0, 2.0]])
