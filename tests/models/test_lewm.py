"""The end-to-end JEPA: its checkpoint round trip through `load_world_model`, the planning
protocol it satisfies, and the unroll the planner and the scorers use."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from arcbench.models.checkpoint import CheckpointError, load_file, save_bytes
from arcbench.models.lewm import Encoder, LeWMConfig, Predictor, Projector, checkpoint_parts
from arcbench.models.plugins import PlanningWorldModel
from arcbench.models.world_model import load_world_model

CONFIG = LeWMConfig(
    image_size=16, action_dim=10, proprio_dim=4, channels=(4, 8), hidden=16, latent=8,
    pred_hidden=16, pred_depth=2,
)  # fmt: skip
STATS = {
    "action_mean": [0.0] * 10,
    "action_std": [2.0] * 10,
    "proprio_mean": [1.0] * 4,
    "proprio_std": [0.5] * 4,
    "frameskip": 5,
}


def write_model(folder: Path, config: LeWMConfig = CONFIG) -> tuple[Path, Path]:
    torch.manual_seed(0)
    encoder_parts, predictor_parts = checkpoint_parts(
        config, Encoder(config), Projector(config), Predictor(config), STATS
    )
    enc, pred = folder / "encoder.pth", folder / "predictor.pth"
    enc.write_bytes(save_bytes(encoder_parts))
    pred.write_bytes(save_bytes(predictor_parts))
    return enc, pred


def test_checkpoint_round_trip_is_a_planning_world_model(tmp_path: Path) -> None:
    enc, pred = write_model(tmp_path)
    model = load_world_model(enc, pred, {"alpha": 0.3})
    assert isinstance(model, PlanningWorldModel)
    assert model.alpha == 0.3 and model.image_size == 16
    saved = load_file(enc)
    for key, value in model.encoder.state_dict().items():
        assert torch.equal(value, saved["encoder"][key]), key
    images = np.random.default_rng(0).integers(0, 255, (3, 16, 16, 3), dtype=np.uint8)
    z = model.encode(images)
    assert z.shape == (3, 1, 8)
    p = model.proprio_features(np.array([[1.0, 1.5, 0.5, 1.0]]))
    assert torch.allclose(p, torch.tensor([[[0.0, 1.0, -1.0, 0.0]]]))


def test_final_latents_unroll_one_chunk_per_model_action(tmp_path: Path) -> None:
    model = load_world_model(*write_model(tmp_path), {})
    actions = np.random.default_rng(1).normal(size=(2, 30, 2))
    chunks = model.model_actions(actions)
    assert chunks.shape == (6, 2, 10)
    assert torch.allclose(chunks[0, 0], torch.from_numpy(actions[0, :5].reshape(-1) / 2).float())
    z0, p0 = torch.zeros(2, 1, CONFIG.latent), torch.zeros(2, 1, 4)
    z, p = model.final_latents(z0, p0, chunks)
    by_hand_z, by_hand_p = z0[:, 0], p0[:, 0]
    for a in chunks:
        by_hand_z, by_hand_p = model.predictor(by_hand_z, by_hand_p, a)
    assert torch.equal(z[:, 0], by_hand_z) and torch.equal(p[:, 0], by_hand_p)


def test_a_wrong_shape_names_the_file_and_key(tmp_path: Path) -> None:
    _, pred = write_model(tmp_path)
    other = tmp_path / "other"
    other.mkdir()
    wider, _ = write_model(other, LeWMConfig(**{**CONFIG.as_dict(), "channels": (4, 9)}))
    with pytest.raises(CheckpointError, match=r"(?s)encoder\.pth \['encoder'\].*expected shape"):
        load_world_model(wider, pred, {})


def test_an_encoder_file_without_its_projector_is_refused(tmp_path: Path) -> None:
    enc, pred = write_model(tmp_path)
    parts = load_file(enc)
    enc.write_bytes(save_bytes({"encoder": parts["encoder"]}))
    with pytest.raises(CheckpointError, match="needs top-level 'projector'"):
        load_world_model(enc, pred, {})
