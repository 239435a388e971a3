"""DINOv2 ViT-S/14 against outputs of the official code (synthetic seeded weights)."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from parity import check_recipe, load, recipe

from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig, normalise_images, vits14


@pytest.fixture(scope="module")
def model_and_data():
    torch.use_deterministic_algorithms(True)
    data = load("dinov2_vits14")
    model = vits14()
    check_recipe(recipe(model, 20261213), data, "")
    return model.eval(), data


def test_architecture_matches_the_release(model_and_data) -> None:
    model, _ = model_and_data
    assert sum(p.numel() for p in model.parameters()) == 22_056_576
    assert len(model.state_dict()) == 175 and model.pos_embed.shape == (1, 1370, 384)


@pytest.mark.parametrize("suffix", ["", "_196"])
def test_patch_tokens_match_official_code(model_and_data, suffix: str) -> None:
    model, data = model_and_data
    with torch.no_grad():
        out = model.forward_features(
            normalise_images(torch.from_numpy(data["images_raw" + suffix]))
        )
    assert np.abs(out["x_norm_patchtokens"].numpy() - data["patch_tokens" + suffix]).max() <= 1e-5
    assert np.abs(out["x_norm_clstoken"].numpy() - data["cls_token_out" + suffix]).max() <= 1e-5


def test_position_grid_is_resized_by_scale_factor_not_size(model_and_data) -> None:
    """Resizing the grid to an output size instead gives different tokens (the reference's trap)."""
    model, _ = model_and_data
    pos = model.interpolate_pos_encoding(256, 224, 224)
    grid = model.pos_embed[:, 1:].reshape(1, 37, 37, 384).permute(0, 3, 1, 2)
    by_size = (
        torch.nn.functional.interpolate(grid, size=(16, 16), mode="bicubic")
        .permute(0, 2, 3, 1)
        .reshape(1, 256, 384)
    )
    assert (pos[:, 1:] - by_size).abs().max() > 1e-3


def test_small_local_configuration_uses_the_same_class() -> None:
    model = DinoVisionTransformer(
        ViTConfig(img_size=64, patch_size=8, embed_dim=32, depth=2, num_heads=2)
    )
    images = torch.randint(0, 256, (3, 64, 64, 3), dtype=torch.uint8)
    assert model.patch_tokens(normalise_images(images)).shape == (3, 64, 32)
