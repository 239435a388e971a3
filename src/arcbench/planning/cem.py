"""The cross-entropy method exactly as the official JEPA-WM `CEMPlanner.plan`.

In normalised model-action units: mean 0 and std `var_scale` re-initialised at every plan (no
warm start), horizon L given by the caller (min(H, chunks left)); each iteration samples
mean + std * noise with sample 0 replaced by the mean, scores every sample with `cost` (the
world model's unroll and the planning objective, one batched call), keeps the `elites` lowest,
and sets mean and std to their mean and unbiased std - no momentum, no clipping. The plan is
the final mean's first min(k, L) steps. Noise comes from the `torch.Generator` the caller
seeds, so a rerun is identical.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import torch

from arcbench.infra.errors import ArcbenchError

Cost = Callable[[torch.Tensor], torch.Tensor]  # actions [L, N, A] -> cost [N]


class PlanningError(ArcbenchError):
    """A plan that cannot be made (a non-finite cost, a bad budget); the message names where."""


@dataclass(frozen=True)
class CEMConfig:
    """The planner's budget (the official names: iterations, num_samples, num_elites, horizon,
    var_scale)."""

    iterations: int
    samples: int
    elites: int
    horizon: int
    var_scale: float = 1.0

    def __post_init__(self) -> None:
        if not 1 <= self.elites <= self.samples:
            raise PlanningError(f"CEM: elites {self.elites} must be in 1..samples {self.samples}")
        if self.elites < 2:
            raise PlanningError("CEM: the unbiased std of the elites needs at least 2 elites")
        if self.iterations < 1 or self.horizon < 1:
            raise PlanningError(f"CEM: iterations and horizon must be >= 1 ({self})")


@torch.inference_mode()
def plan(
    cost: Cost,
    length: int,
    action_dim: int,
    config: CEMConfig,
    generator: torch.Generator,
    keep: int,
    where: str = "plan",
) -> torch.Tensor:
    """The CEM mean after `config.iterations`, its first min(keep, length) steps, [steps, A].

    `cost` gets every sample of an iteration at once; a non-finite cost stops the plan with an
    error naming `where` (env, episode and plan) and the iteration. The bookkeeping is fused
    where torch allows (addcmul, std_mean, one sum to test finiteness), because on a cheap cost
    it is what a plan's time is spent on (bench/peer_cem.py)."""
    mean = torch.zeros(length, action_dim)
    std = torch.full((length, action_dim), float(config.var_scale))
    for iteration in range(config.iterations):
        noise = torch.randn(length, config.samples, action_dim, generator=generator)
        actions = torch.addcmul(mean[:, None], std[:, None], noise)
        actions[:, 0] = mean
        costs = cost(actions)
        # a sum is non-finite iff a cost is (or finite costs overflow it: then the exact test)
        if not torch.isfinite(costs.sum()) and not torch.isfinite(costs).all():
            bad = int((~torch.isfinite(costs)).sum())
            raise PlanningError(
                f"{where}: iteration {iteration}: {bad} of {config.samples} sample costs are "
                "not finite (NaN or inf); the objective must return finite costs"
            )
        elite = actions.index_select(1, torch.topk(costs, config.elites, largest=False).indices)
        std, mean = torch.std_mean(elite, dim=1)  # unbiased std (correction 1), as the official
    return mean[: min(keep, length)]
