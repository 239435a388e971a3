"""A tiny random world model for the Wall simulator (32-px images, 2-D actions x frameskip 5):
the planner's tests need a real model and a real simulator, not a good model. And a progress
callback that stops a long job part way, as a kill would."""

from __future__ import annotations

from collections.abc import Callable

import torch

from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig
from arcbench.models.predictor_adaln import AdaLNConfig, AdaLNPredictor, ProprioEncoder
from arcbench.models.world_model import WorldModel


def tiny_model() -> WorldModel:
    torch.manual_seed(0)
    enc = DinoVisionTransformer(
        ViTConfig(img_size=32, patch_size=8, embed_dim=16, depth=1, num_heads=2)
    )
    cfg = AdaLNConfig(enc_dim=16, pred_dim=16, proprio_emb_dim=8, action_dim=10, proprio_dim=2,
                      depth=1, num_heads=2, grid=(4, 4))  # fmt: skip
    stats = {"action_mean": [0.0] * 10, "action_std": [0.5] * 10, "proprio_mean": [32.0, 32.0],
             "proprio_std": [16.0, 16.0], "frameskip": 5}  # fmt: skip
    return WorldModel(enc, AdaLNPredictor(cfg), ProprioEncoder(2, 8), stats, image_size=32)


def stop_after(units: int) -> Callable[[int], None]:
    """A progress callback that raises KeyboardInterrupt (what a kill looks like from inside)
    once `units` units have finished: the resume tests' stopped run."""
    finished = []

    def progress(n: int) -> None:
        finished.append(n)
        if len(finished) == units:
            raise KeyboardInterrupt

    return progress
