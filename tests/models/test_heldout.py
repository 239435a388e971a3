"""The held-out loss is the predictor's own training loss, window by window, per trajectory."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from test_local import ARCH, _data, _settings, _stats

from arcbench.models.checkpoint import save_bytes
from arcbench.models.heldout import heldout_losses
from arcbench.models.local import (
    state_parts,
    train_local_encoder,
    train_local_predictor,
    training_arrays,
)
from arcbench.models.train import _window_loss, encode_frames
from arcbench.models.world_model import WorldModel, load_world_model


def _model(tmp_path: Path, epochs: int) -> WorldModel:
    """A tiny stand-in trained on `_data()`, loaded from its files as the rule loads it."""
    settings = {"arch": ARCH, "objective": "none", "steps": 0, "batch": 2, "lr": 0.0, "seed": 0}
    encoder = state_parts(train_local_encoder(_data()["images"], settings | {"device": "cpu"}))
    predictor = train_local_predictor(_data(), _stats(), encoder, _settings(epochs))
    (tmp_path / "encoder.pth").write_bytes(save_bytes(encoder))
    (tmp_path / f"predictor{epochs}.pth").write_bytes(save_bytes(predictor))
    return load_world_model(tmp_path / "encoder.pth", tmp_path / f"predictor{epochs}.pth", {})


def _one_window_at_a_time(model: WorldModel, data: dict, hist: int, rollout: int) -> np.ndarray:
    """The reference: each window alone through the training loss, averaged per trajectory."""
    latents = torch.from_numpy(encode_frames(model.encoder, data["images"]))
    actions, proprio = training_arrays(data, model.stats)
    span = hist + rollout - 1
    out = []
    with torch.inference_mode():
        for t in range(len(latents)):
            losses = []
            for start in range(latents.shape[1] - span):
                frames = np.arange(start, start + span + 1)
                z = latents[t : t + 1, frames]
                p = model.proprio_encoder(
                    torch.from_numpy(proprio[t : t + 1, frames]), model.tokens
                )
                a = torch.from_numpy(actions[t : t + 1, frames[:span]])
                losses.append(float(_window_loss(model.predictor, z, p, a, hist, rollout)))
            out.append(np.mean(losses))
    return np.array(out)


def test_heldout_loss_is_the_mean_training_loss_of_each_trajectorys_windows(tmp_path) -> None:
    model, data, ticks = _model(tmp_path, 2), _data(frames=8), []
    latents = encode_frames(model.encoder, data["images"])
    losses = heldout_losses(model, latents, data, hist=2, rollout_steps=2, progress=ticks.append)
    assert losses.shape == (2,) and losses.dtype == np.float64 and len(ticks) == 2
    np.testing.assert_allclose(losses, _one_window_at_a_time(model, data, 2, 2), rtol=1e-5)
    flipped = {k: v[::-1] for k, v in data.items()}  # a trajectory's loss is its own
    np.testing.assert_allclose(
        heldout_losses(model, latents[::-1].copy(), flipped, 2, 2), losses[::-1], rtol=1e-6
    )
