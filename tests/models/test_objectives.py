"""The planning objectives on tensors whose answers are worked out by hand."""

from __future__ import annotations

import torch

from arcbench.models.objectives import l1, official_l2, repr_sim, visual_l2


def test_official_l2_is_a_mean_of_squares_plus_alpha_proprio() -> None:
    goal_v, goal_p = torch.zeros(1, 2, 2), torch.zeros(1, 2, 1)
    pred_v = torch.tensor([[[1.0, 1.0], [1.0, 3.0]]])  # squares 1, 1, 1, 9 -> mean 3
    pred_p = torch.tensor([[[2.0], [0.0]]])  # squares 4, 0 -> mean 2
    torch.testing.assert_close(
        official_l2(pred_v, pred_p, goal_v, goal_p, 0.1), torch.tensor([3.2])
    )
    torch.testing.assert_close(
        l1(pred_v, pred_p, goal_v, goal_p, 0.1), torch.tensor([1.5 + 0.1 * 1.0])
    )
    # the visual-only row ignores the proprio error and the alpha it is handed
    torch.testing.assert_close(visual_l2(pred_v, pred_p, goal_v, goal_p, 0.1), torch.tensor([3.0]))


def test_repr_sim_prefers_aligned_latents() -> None:
    goal_v, goal_p = torch.tensor([[[1.0, 0.0]]]), torch.tensor([[[1.0]]])
    pred_v = torch.tensor([[[2.0, 0.0]], [[0.0, 1.0]]])
    pred_p = torch.tensor([[[1.0]], [[-1.0]]])
    costs = repr_sim(pred_v, pred_p, goal_v, goal_p, 0.1)
    torch.testing.assert_close(costs, torch.tensor([-1.1, -0.0 + 0.1]))
