"""The JEPA-WM AdaLN predictor, its proprio encoder and the unroll with the L2 cost, against
outputs of the official code; plus the frame-causal mask and the RoPE layout."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from parity import check_recipe, load, recipe

from arcbench.models.objectives import official_l2
from arcbench.models.predictor_adaln import (
    AdaLNConfig,
    AdaLNPredictor,
    ProprioEncoder,
    frame_causal_mask,
    pair_partner,
    rope_3d,
)
from arcbench.models.rollout import unroll


@pytest.fixture(scope="module")
def models():
    torch.use_deterministic_algorithms(True)
    data = load("jepawm_adaln_pusht")
    predictor = AdaLNPredictor(AdaLNConfig())
    proprio = ProprioEncoder(4, 16)
    check_recipe(recipe(predictor, 20261214), data, "predictor")
    check_recipe(recipe(proprio, 20261214), data, "proprio")  # a fresh generator, same seed
    return predictor.eval(), proprio.eval(), data


def test_sizes_match_the_release(models) -> None:
    predictor, proprio, _ = models
    assert (
        sum(p.numel() for p in predictor.parameters()) == 17_626_480
        and len(predictor.state_dict()) == 92
    )
    assert sum(p.numel() for p in proprio.parameters()) == 80


def test_forward_matches_official_code(models) -> None:
    predictor, proprio, data = models
    with torch.no_grad():
        feat = proprio(torch.from_numpy(data["fwd_proprio_raw"]), 256)
        vis, prop = predictor(
            torch.from_numpy(data["fwd_z"]), torch.from_numpy(data["fwd_actions"]), feat
        )
    assert np.abs(feat.numpy() - data["fwd_proprio_feat"]).max() <= 1e-5
    assert np.abs(vis.numpy() - data["fwd_pred_visual"]).max() <= 1e-5
    assert np.abs(prop.numpy() - data["fwd_pred_proprio"]).max() <= 1e-5


def test_unroll_and_l2_costs_match_official_code(models) -> None:
    predictor, proprio, data = models
    with torch.no_grad():
        ctx_p = proprio(torch.from_numpy(data["ur_ctx_proprio_raw"]), 256)[:, 0]
        goal_p = proprio(torch.from_numpy(data["ur_goal_proprio_raw"]), 256)[:, 0]
        vis, prop = unroll(
            predictor,
            torch.from_numpy(data["ur_ctx_visual"])[:, 0],
            ctx_p,
            torch.from_numpy(data["ur_actions"]),
        )
        costs = official_l2(vis, prop, torch.from_numpy(data["ur_goal_visual"])[:, 0], goal_p, 0.1)
    assert vis.shape == (7, 5, 256, 384) and prop.shape == (7, 5, 256, 16)
    assert np.abs(vis[-1].numpy() - data["ur_visual_final"]).max() <= 1e-5
    assert np.abs(vis[:, 0].numpy() - data["ur_visual_cand0"]).max() <= 1e-5
    assert np.abs(prop.numpy() - data["ur_proprio"]).max() <= 1e-5
    assert np.abs(costs[-1].numpy() / data["ur_costs"] - 1).max() <= 1e-5
    assert np.abs(costs.numpy() / data["ur_costs_per_step"] - 1).max() <= 1e-5


def test_a_future_frame_does_not_change_an_earlier_prediction() -> None:
    torch.manual_seed(0)
    config = AdaLNConfig(
        enc_dim=16,
        pred_dim=16,
        proprio_emb_dim=8,
        action_dim=4,
        proprio_dim=2,
        depth=2,
        num_heads=2,
        grid=(2, 2),
    )
    predictor = AdaLNPredictor(config).eval()
    z, a, p = torch.randn(1, 3, 4, 16), torch.randn(1, 3, 4), torch.randn(1, 3, 4, 8)
    with torch.no_grad():
        base_v, base_p = predictor(z, a, p)
        z2, a2 = z.clone(), a.clone()
        z2[:, 2] += 5.0
        a2[:, 2] -= 3.0
        alt_v, alt_p = predictor(z2, a2, p)
    torch.testing.assert_close(alt_v[:, :2], base_v[:, :2], rtol=0, atol=1e-6)
    torch.testing.assert_close(alt_p[:, :2], base_p[:, :2], rtol=0, atol=1e-6)
    assert (alt_v[:, 2] - base_v[:, 2]).abs().max() > 1e-3
    mask = frame_causal_mask(3, 4)
    assert mask[4, 0] and not mask[0, 4] and mask[11, 0] and mask.dtype == torch.bool


def test_last_only_is_the_last_frame_of_the_full_forward() -> None:
    """The unroll's fast path (the last block skips the discarded frames) changes nothing."""
    torch.manual_seed(1)
    config = AdaLNConfig(
        enc_dim=16,
        pred_dim=12,
        proprio_emb_dim=4,
        action_dim=4,
        proprio_dim=2,
        depth=3,
        num_heads=2,
        grid=(2, 3),
    )
    predictor = AdaLNPredictor(config).eval()
    z, a, p = torch.randn(2, 3, 6, 16), torch.randn(2, 3, 4), torch.randn(2, 3, 6, 4)
    with torch.no_grad():
        full_v, full_p = predictor(z, a, p)
        last_v, last_p = predictor(z, a, p, last_only=True)
    assert last_v.shape == (2, 1, 6, 16) and last_p.shape == (2, 1, 6, 4)
    torch.testing.assert_close(last_v, full_v[:, -1:], rtol=0, atol=1e-6)
    torch.testing.assert_close(last_p, full_p[:, -1:], rtol=0, atol=1e-6)


def test_rope_uses_tiled_frequencies_and_interleaved_partners() -> None:
    x = torch.zeros(1, 1, 1, 25)
    x[..., 1] = 1.0  # element 1 of the frame chunk; its partner is element 0
    out = rope_3d(x, torch.tensor([[2, 0, 0]]))
    omega1 = 10000.0 ** (-1 / 4)
    # element 0 gets -x[1] * sin(p * omega[0]); element 1 keeps x[1] * cos(p * omega[1])
    torch.testing.assert_close(out[..., 0].item(), -np.sin(2 * 1.0), rtol=0, atol=1e-6)
    torch.testing.assert_close(out[..., 1].item(), float(np.cos(2 * omega1)), rtol=0, atol=1e-6)
    unrotated = torch.randn(1, 1, 1, 25)
    torch.testing.assert_close(
        rope_3d(unrotated, torch.tensor([[3, 1, 2]]))[..., 24], unrotated[..., 24]
    )


@pytest.mark.parametrize("head_dim", [20, 25, 64])
def test_pair_partner_swaps_every_pair_and_keeps_an_odd_last_dim(head_dim: int) -> None:
    x = torch.randn(2, 3, head_dim)
    swapped = torch.arange(head_dim)
    even = head_dim - head_dim % 2
    swapped[:even] = swapped[:even].reshape(-1, 2).flip(-1).reshape(-1)
    assert torch.equal(pair_partner(x), x[..., swapped])
