"""Planning objectives: how a predicted final latent is compared with the goal's latent.

`official_l2` is JEPA-WM's `ReprTargetDistMPCObjective`: the mean squared error over all visual
elements plus alpha (0.1 in every released sim config) times the mean squared error over the
per-patch proprio features, taken at the final predicted step only. It is an MSE, not the L2
norm the README's formula suggests. `l1` is the same with absolute errors; `repr_sim` is minus the
cosine similarity of the flattened tensors (visual, plus alpha times proprio). `visual_l2` is
`official_l2` at alpha 0: the visual-only objective, so a table can show what the proprio term
contributes without a second config. `proprio_l2` is the proprio term alone (the proprio MSE to
the goal's proprio): the objective of the proprio-only control, which has no latent to compare.
Lower is preferred for every objective.
"""

from __future__ import annotations

from collections.abc import Callable

import torch
import torch.nn.functional as F

Objective = Callable[[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor, float], torch.Tensor]


def official_l2(
    pred_v: torch.Tensor,
    pred_p: torch.Tensor,
    goal_v: torch.Tensor,
    goal_p: torch.Tensor,
    alpha: float,
) -> torch.Tensor:
    """pred/goal visual [..., N, E] and proprio features [..., N, P] -> cost [...]."""
    return ((goal_v - pred_v) ** 2).mean(dim=(-2, -1)) + alpha * ((goal_p - pred_p) ** 2).mean(
        dim=(-2, -1)
    )


def l1(
    pred_v: torch.Tensor,
    pred_p: torch.Tensor,
    goal_v: torch.Tensor,
    goal_p: torch.Tensor,
    alpha: float,
) -> torch.Tensor:
    return (goal_v - pred_v).abs().mean(dim=(-2, -1)) + alpha * (goal_p - pred_p).abs().mean(
        dim=(-2, -1)
    )


def repr_sim(
    pred_v: torch.Tensor,
    pred_p: torch.Tensor,
    goal_v: torch.Tensor,
    goal_p: torch.Tensor,
    alpha: float,
) -> torch.Tensor:
    goal_v, goal_p = goal_v.expand_as(pred_v), goal_p.expand_as(pred_p)
    cos_v = F.cosine_similarity(pred_v.flatten(-2), goal_v.flatten(-2), dim=-1)
    cos_p = F.cosine_similarity(pred_p.flatten(-2), goal_p.flatten(-2), dim=-1)
    return -(cos_v + alpha * cos_p)


def visual_l2(
    pred_v: torch.Tensor,
    pred_p: torch.Tensor,
    goal_v: torch.Tensor,
    goal_p: torch.Tensor,
    alpha: float,
) -> torch.Tensor:
    """`official_l2` with the proprio term dropped, whatever the configured alpha."""
    return official_l2(pred_v, pred_p, goal_v, goal_p, 0.0)


def proprio_l2(
    pred_v: torch.Tensor,
    pred_p: torch.Tensor,
    goal_v: torch.Tensor,
    goal_p: torch.Tensor,
    alpha: float,
) -> torch.Tensor:
    """The proprio MSE to the goal's proprio, whatever the latents (they may be zero-width)."""
    return ((goal_p - pred_p) ** 2).mean(dim=(-2, -1))


OBJECTIVES: dict[str, Objective] = {
    "official_l2": official_l2,
    "l1": l1,
    "repr_sim": repr_sim,
    "visual_l2": visual_l2,
    "proprio_l2": proprio_l2,
}
