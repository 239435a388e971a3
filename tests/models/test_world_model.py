"""The shared world-model loader with a V-JEPA backbone: a released V-JEPA encoder file (here at
reduced width and depth, released key layout) beside a DINO-WM predictor checkpoint scores
candidates through the same `WorldModel` as the DINOv2 models."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from arcbench.models.checkpoint import save_bytes
from arcbench.models.objectives import official_l2
from arcbench.models.predictor_adaln import ProprioEncoder
from arcbench.models.predictor_dinowm import DinoWMConfig, DinoWMPredictor
from arcbench.models.vjepa import VJepaConfig, VJepaEncoder, frame_tokens, preprocess
from arcbench.models.world_model import load_world_model

# one 64-wide head, so the RoPE split is V-JEPA 2's (20/20/20 + 4); 16 x 16 tokens at 256 px
ENCODER = VJepaConfig(version=2, embed_dim=64, depth=1, num_heads=1, mlp_hidden=128)


def test_a_released_vjepa_encoder_serves_the_world_model(tmp_path: Path) -> None:
    torch.manual_seed(0)
    encoder = VJepaEncoder(ENCODER)
    release = {"encoder": {f"module.backbone.{k}": v for k, v in encoder.state_dict().items()}}
    (tmp_path / "vitl.pt").write_bytes(save_bytes(release))
    cfg = DinoWMConfig(enc_dim=64, proprio_emb_dim=4, action_emb_dim=4, depth=1, num_heads=2,
                       dim_head=8, mlp_dim=32, grid=(16, 16))  # fmt: skip
    model, proprio = DinoWMPredictor(cfg), ProprioEncoder(4, 4)
    released = {
        "predictor": model.predictor.state_dict(),
        "action_encoder": model.action_encoder.state_dict(),
        "proprio_encoder": proprio.state_dict(),
    }
    (tmp_path / "wm.pth.tar").write_bytes(save_bytes(released))
    settings = {
        "arch": {
            "encoder": {**ENCODER.as_dict(), "family": "vjepa"},
            "predictor": {**cfg.as_dict(), "family": "dino_wm"},
            "image_size": 64,
        },
        "data_stats": {"action_mean": [0.0] * 10, "action_std": [1.0] * 10,
                       "proprio_mean": [0.0] * 4, "proprio_std": [1.0] * 4},
    }  # fmt: skip
    wm = load_world_model(tmp_path / "vitl.pt", tmp_path / "wm.pth.tar", settings)
    assert isinstance(wm.encoder, VJepaEncoder)
    images = np.random.default_rng(0).integers(0, 256, size=(2, 64, 64, 3), dtype=np.uint8)
    z = wm.encode(images)
    # JEPA-WM's path: resize every frame to 256, normalise, a tubelet of itself
    expected = frame_tokens(
        encoder.eval(), preprocess(torch.from_numpy(images).permute(0, 3, 1, 2), 256)
    )
    torch.testing.assert_close(z, expected, atol=1e-4, rtol=0)
    p = wm.proprio_features(np.zeros((2, 4)))
    vis, prop = wm.final_latents(
        z[:1].expand(3, -1, -1), p[:1].expand(3, -1, -1), wm.model_actions(np.zeros((3, 30, 2)))
    )
    assert vis.shape == (3, 256, 64)
    assert torch.isfinite(official_l2(vis, prop, z[1:], p[1:], 0.1)).all()
