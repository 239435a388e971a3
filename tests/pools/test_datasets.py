"""Offline datasets: layout, determinism, and statistics over model actions."""

from __future__ import annotations

import io

import numpy as np
import pytest

from arcbench.envs.registry import make_env
from arcbench.formats.arrays import npz_bytes
from arcbench.pools.datasets import DatasetSpec, generate, normalisation_stats


@pytest.mark.parametrize("env_name", ["pointmaze", "wall", "pusht", "metaworld"])
def test_layout_and_determinism(env_name: str) -> None:
    env = make_env(env_name, {"grid_k": 4})
    spec = DatasetSpec(env=env_name, trajectories=3, length=10, image_size=32)
    data = generate(env, spec, root_seed=0)
    assert data["states"].shape == (3, 11, env.state_dim)
    assert data["actions"].shape == (3, 10, env.action_dim)
    assert data["images"].shape == (3, 3, 32, 32, 3) and data["images"].dtype == np.uint8
    assert data["proprio"].shape == (3, 3, env.proprio_dim)
    np.testing.assert_array_equal(data["proprio"][:, 1], env.proprio(data["states"][:, 5]))
    again = generate(env, spec, root_seed=0)
    assert npz_bytes(data) == npz_bytes(again)
    loaded = np.load(io.BytesIO(npz_bytes(data)))
    np.testing.assert_array_equal(loaded["images"], data["images"])


def test_wall_walks_start_in_rooms_and_cross_the_door() -> None:
    env = make_env("wall", {})
    data = generate(
        env, DatasetSpec("wall", trajectories=64, length=50, image_size=16), root_seed=1
    )
    x0 = data["states"][:, 0, 0]
    assert np.all((x0 < 29) | (x0 > 35))
    side = data["states"][..., 0] < 32
    assert (side[:, 0] != side[:, -1]).any()  # some trajectories pass through the door


def test_stats_are_over_frameskip_chunks() -> None:
    actions = np.arange(2 * 10 * 2, dtype=float).reshape(2, 10, 2)
    stats = normalisation_stats({"actions": actions, "proprio": np.ones((2, 3, 4))}, frameskip=5)
    assert len(stats["action_mean"]) == 10
    chunks = actions.reshape(2, 2, 10).reshape(-1, 10)
    np.testing.assert_allclose(stats["action_mean"], chunks.mean(axis=0))
    assert stats["proprio_std"] == [1e-6] * 4  # constant dimensions are floored, not zero
