"""The DINO-WM predictor family: released key names and shapes, the checkpoint size check of the
reference, the frame-causal mask, and scoring through the shared world-model loader."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from arcbench.models.checkpoint import save_bytes
from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig
from arcbench.models.objectives import official_l2
from arcbench.models.predictor_adaln import ProprioEncoder
from arcbench.models.predictor_dinowm import DinoWMConfig, DinoWMPredictor
from arcbench.models.world_model import load_world_model


def test_released_key_names_shapes_and_size() -> None:
    wall = DinoWMConfig(proprio_emb_dim=10, action_emb_dim=10, proprio_dim=2)  # D = 384 + 10 + 10
    model = DinoWMPredictor(wall)
    state = model.predictor.state_dict()
    assert state["pos_embedding"].shape == (1, 4 * 256, 404)
    assert state["transformer.layers.0.0.to_qkv.weight"].shape == (3 * 16 * 64, 404)
    assert "transformer.layers.0.0.to_qkv.bias" not in state
    assert state["transformer.layers.5.0.bias"].shape == (1, 1, 1024, 1024)  # the saved mask buffer
    assert {
        "transformer.layers.0.1.net.0.weight",
        "transformer.layers.0.1.net.1.weight",
        "transformer.layers.0.1.net.4.weight",
    } <= set(state)
    assert model.action_encoder.state_dict()["patch_embed.weight"].shape == (10, 10, 1)
    # weights + two Adam moments + the mask buffers ~ the published 268,848,363 B of dino_wm_wall
    params = sum(p.numel() for p in model.parameters()) + sum(
        p.numel() for p in ProprioEncoder(2, 10).parameters()
    )
    size = 4 * (3 * params + sum(b.numel() for b in model.buffers()))
    assert abs(size - 268_848_363) / 268_848_363 < 1e-3


def test_a_future_frame_does_not_change_an_earlier_prediction() -> None:
    torch.manual_seed(0)
    model = DinoWMPredictor(
        DinoWMConfig(
            enc_dim=8,
            proprio_emb_dim=4,
            action_emb_dim=4,
            depth=1,
            num_heads=2,
            dim_head=8,
            mlp_dim=16,
            grid=(2, 2),
        )
    ).eval()
    z, a, p = torch.randn(1, 3, 4, 8), torch.randn(1, 3, 10), torch.randn(1, 3, 4, 4)
    with torch.no_grad():
        base, _ = model(z, a, p)
        z2 = z.clone()
        z2[:, 2] += 3.0
        alt, _ = model(z2, a, p)
    torch.testing.assert_close(alt[:, :2], base[:, :2], rtol=0, atol=1e-6)


def test_loads_and_scores_through_the_shared_loader(tmp_path: Path) -> None:
    torch.manual_seed(0)
    enc_cfg = ViTConfig(img_size=32, patch_size=8, embed_dim=16, depth=1, num_heads=2)
    cfg = DinoWMConfig(
        enc_dim=16,
        proprio_emb_dim=4,
        action_emb_dim=4,
        depth=1,
        num_heads=2,
        dim_head=8,
        mlp_dim=32,
        grid=(4, 4),
    )
    model, proprio = DinoWMPredictor(cfg), ProprioEncoder(4, 4)
    (tmp_path / "enc.pth").write_bytes(save_bytes(DinoVisionTransformer(enc_cfg).state_dict()))
    released = {
        "predictor": {f"module.{k}": v for k, v in model.predictor.state_dict().items()},
        "action_encoder": model.action_encoder.state_dict(),
        "proprio_encoder": proprio.state_dict(),
        "opt": None,
        "epoch": 1,
    }
    (tmp_path / "dino_wm.pth.tar").write_bytes(save_bytes(released))
    settings = {
        "arch": {
            "encoder": enc_cfg.as_dict(),
            "predictor": {**cfg.as_dict(), "family": "dino_wm"},
            "image_size": 32,
        },
        "data_stats": {
            "action_mean": [0.0] * 10,
            "action_std": [1.0] * 10,
            "proprio_mean": [0.0] * 4,
            "proprio_std": [1.0] * 4,
        },
    }
    wm = load_world_model(tmp_path / "enc.pth", tmp_path / "dino_wm.pth.tar", settings)
    images = np.random.default_rng(0).integers(0, 256, size=(2, 32, 32, 3), dtype=np.uint8)
    z = wm.encode(images)
    p = wm.proprio_features(np.zeros((2, 4)))
    vis, prop = wm.final_latents(
        z[:1].expand(3, -1, -1), p[:1].expand(3, -1, -1), wm.model_actions(np.zeros((3, 30, 2)))
    )
    assert official_l2(vis, prop, z[1:], p[1:], 0.1).shape == (3,)
