"""The end-to-end JEPA: its checkpoint round trip through `load_world_model`, the planning
protocol it satisfies, and the unroll the planner and the scorers use."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from arcbench.models.checkpoint import CheckpointError, load_file, save_bytes
from arcbench.models.lewm import (
    Encoder,
    LeWMConfig,
    Past,
    Predictor,
    Projector,
    checkpoint_parts,
)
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


HISTORY = LeWMConfig(**{**CONFIG.as_dict(), "channels": CONFIG.channels, "history": 3})


def test_history_pads_a_missing_past_with_invalid_slots(tmp_path: Path) -> None:
    model = load_world_model(*write_model(tmp_path, HISTORY), {})
    assert model.history == 3
    rng = np.random.default_rng(2)
    images = rng.integers(0, 255, (2, 16, 16, 3), dtype=np.uint8)
    proprio = rng.normal(size=(2, 4))
    ctx_v, ctx_p = model.encode(images[:1]), model.proprio_features(proprio[:1])
    actions = torch.from_numpy(rng.normal(size=(4, 5, 10)).astype(np.float32))
    ctx_v, ctx_p = ctx_v.expand(5, -1, -1), ctx_p.expand(5, -1, -1)

    empty = Past.empty(HISTORY, 1)
    assert empty.valid.tolist() == [[0.0, 0.0]] and not empty.z.any()
    no_past = model.final_latents(ctx_v, ctx_p, actions)
    padded = model.final_latents(ctx_v, ctx_p, actions, empty)
    assert torch.equal(no_past[0], padded[0])  # no past is all-invalid slots
    # one executed chunk fills the newest slot only
    chunk = rng.normal(size=(1, 5, 2))
    one = model.past_context(images[1:], proprio[1:], chunk)
    assert one.valid.tolist() == [[0.0, 1.0]]
    assert torch.equal(one.z[0, 1], model.encode(images[1:])[0, 0])
    assert torch.equal(one.a[0, 1], model.model_actions(chunk.reshape(1, 5, 2))[0, 0])
    with_past = model.final_latents(ctx_v, ctx_p, actions, one)
    assert not torch.equal(with_past[0], no_past[0])  # the model reads it
    # an invalid slot's contents never reach the prediction
    junk = Past(one.z.clone(), one.p.clone(), one.a.clone(), one.valid)
    junk.z[0, 0], junk.a[0, 0] = 7.0, -3.0
    assert torch.equal(model.final_latents(ctx_v, ctx_p, actions, junk)[0], with_past[0])
    three = (np.concatenate([images, images[:1]]), proprio[[0, 1, 0]], chunk.repeat(3, 0))
    with pytest.raises(ValueError, match=r"3 frames, .* at most 2 slots"):
        model.past_context(*three)


def test_history_one_is_the_history_free_network() -> None:
    widths = [Predictor(c).net[0].in_features for c in (CONFIG, HISTORY)]
    slot = 8 + 4 + 10  # latent, proprio, action
    assert widths == [slot, slot + 2 * (slot + 1)]  # two past slots, each with its flag
    assert (
        "history" in CONFIG.as_dict()
        and LeWMConfig.from_dict({k: v for k, v in CONFIG.as_dict().items() if k != "history"})
        == CONFIG
    )  # checkpoints written before history load as history 1
