"""The proprio-only control: lewm's predictor without the image input, trained on lewm's
dataset with lewm's settings; deterministic, loadable, and blind to every frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from arcbench.envs.wall import WallEnv
from arcbench.models.checkpoint import save_bytes
from arcbench.models.lewm_training import LeWMSettings
from arcbench.models.proprio_only import ProprioOnlyModel, train_proprio_only
from arcbench.models.world_model import load_world_model
from arcbench.planning.episodes import LatentCost
from arcbench.runtime import rng

# lewm's recipe: the encoder's dims are lewm's too, but the control has no encoder to use them
ARCH = {"channels": [4, 8], "hidden": 16, "latent": 8, "pred_hidden": 16, "pred_depth": 2}
STATS = {
    "action_mean": [0.0] * 10,
    "action_std": [0.5] * 10,
    "proprio_mean": [32.0, 32.0],
    "proprio_std": [16.0, 16.0],
    "frameskip": 5,
}


def _data() -> dict[str, np.ndarray]:
    """Wall trajectories: the dot moves by the actions (proprio = state), no frames at all."""
    env, gen = WallEnv(), np.random.default_rng(0)
    starts = np.stack([env.sample_anchor(rng(0, "start", i), "train").start for i in range(12)])
    actions = gen.normal(0.0, 0.5, size=(12, 25, 2))
    states = env.rollout(starts, actions)
    frames = states[:, ::5]
    proprio = env.proprio(frames.reshape(-1, frames.shape[-1])).reshape(*frames.shape[:2], -1)
    return {"actions": actions, "proprio": proprio}


def _settings(**changes: object) -> LeWMSettings:
    base = dict(
        arch=ARCH, steps=30, batch=8, lr=3e-3, rollout_steps=2, sigreg_weight=0.09,
        projections=32, knots=17, val_fraction=0.2, seed=0,
    )  # fmt: skip
    return LeWMSettings(**{**base, **changes})


def test_same_settings_same_bytes_and_the_recipe_is_lewms() -> None:
    (first, report), (second, _) = (
        train_proprio_only(_data(), STATS, _settings(), 32) for _ in "ab"
    )
    assert save_bytes(first) == save_bytes(second)
    assert first["arch"]["family"] == "proprio_only" and first["arch"]["latent"] == 0
    assert (first["arch"]["pred_hidden"], first["arch"]["pred_depth"]) == (16, 2)  # lewm's
    assert report["val_trajectories"] == 2 and np.isfinite(report["val_proprio_mse_final"])
    other, _ = train_proprio_only(_data(), STATS, _settings(seed=1), 32)
    assert save_bytes(other) != save_bytes(first)


def test_training_learns_the_dynamics() -> None:
    _, short = train_proprio_only(_data(), STATS, _settings(steps=1), 32)
    _, long = train_proprio_only(_data(), STATS, _settings(steps=200), 32)
    assert long["val_proprio_mse_1"] < 0.5 * short["val_proprio_mse_1"]


@pytest.fixture(scope="module")
def control(tmp_path_factory: pytest.TempPathFactory) -> tuple[ProprioOnlyModel, Path]:
    parts, _ = train_proprio_only(_data(), STATS, _settings(), 32)
    path = tmp_path_factory.mktemp("proprio_only") / "predictor.pth"
    path.write_bytes(save_bytes(parts))
    model = load_world_model(None, path, {"alpha": 0.1})  # no encoder file
    assert isinstance(model, ProprioOnlyModel)
    return model, path


def test_the_control_never_reads_an_image(control, monkeypatch: pytest.MonkeyPatch) -> None:
    """The same plan costs whatever the rendered frames hold: a corrupted frame changes
    nothing, and the latent it compares is zero-width."""
    model, _ = control
    env = WallEnv()
    anchor = env.sample_anchor(rng(0, "episodes", 0), "test")
    actions = torch.randn(6, 16, 10, generator=torch.Generator().manual_seed(0))

    def costs() -> torch.Tensor:
        cost = LatentCost(model, env, anchor.goal, "proprio_l2")
        cost.observe(anchor.start)
        return cost(actions)

    clean = costs()
    real_render = env.render
    noise = np.random.default_rng(1)

    def corrupted(states: np.ndarray, size: int) -> np.ndarray:
        frames = real_render(states, size)
        return noise.integers(0, 256, size=frames.shape, dtype=np.uint8)

    monkeypatch.setattr(env, "render", corrupted)
    assert torch.equal(clean, costs())
    assert model.encode(np.zeros((3, 32, 32, 3), np.uint8)).shape == (3, 1, 0)
    assert torch.isfinite(clean).all() and clean.std() > 0  # the proprio still ranks the plans


def test_a_checkpoint_without_an_encoder_file_names_its_family(control) -> None:
    _, path = control
    model = load_world_model(None, path, {"alpha": 0.1})
    assert model.history == 1 and model.normalisation.frameskip == 5
