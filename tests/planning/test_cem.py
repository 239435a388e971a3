"""The CEM planner against hand computations: convergence, sample 0, unbiased std, plan length."""

from __future__ import annotations

import pytest
import torch

from arcbench.planning.cem import CEMConfig, PlanningError, plan

TARGET = torch.tensor([[0.7, -1.2], [0.3, 0.0], [-0.5, 2.0]])  # [L, A]


def _quadratic(actions: torch.Tensor) -> torch.Tensor:
    return ((actions - TARGET[:, None]) ** 2).sum(dim=(0, 2))


def test_cem_converges_to_the_minimum_of_a_quadratic() -> None:
    config = CEMConfig(iterations=30, samples=200, elites=20, horizon=3)
    mean = plan(_quadratic, 3, 2, config, torch.Generator().manual_seed(0), keep=3)
    assert torch.allclose(mean, TARGET, atol=1e-3)


def test_each_iteration_matches_a_hand_computation() -> None:
    """Sample 0 is the mean; elites are the lowest costs; mean/std are their mean and unbiased
    std; no momentum, no clipping; the plan is mean[:min(k, L)]."""
    config = CEMConfig(iterations=2, samples=6, elites=3, horizon=3)
    seen: list[torch.Tensor] = []

    def cost(actions: torch.Tensor) -> torch.Tensor:
        seen.append(actions.clone())
        return _quadratic(actions)

    got = plan(cost, 3, 2, config, torch.Generator().manual_seed(5), keep=2)
    gen = torch.Generator().manual_seed(5)
    mean, std = torch.zeros(3, 2), torch.ones(3, 2)
    for it in range(2):
        samples = mean[:, None] + std[:, None] * torch.randn(3, 6, 2, generator=gen)
        samples[:, 0] = mean
        # the planner fuses mean + std * noise (one rounding): equal to float32 precision
        assert torch.allclose(seen[it], samples, rtol=0, atol=1e-6)
        assert torch.allclose(seen[it][:, 0], mean, rtol=0, atol=1e-6)
        elite = samples[:, torch.argsort(_quadratic(samples))[:3]]
        mean, std = elite.mean(dim=1), elite.std(dim=1, unbiased=True)
    assert got.shape == (2, 2) and torch.allclose(got, mean[:2])


def test_plan_length_is_min_of_k_and_the_horizon_left() -> None:
    config = CEMConfig(iterations=1, samples=4, elites=2, horizon=6)
    gen = torch.Generator().manual_seed(0)
    assert plan(_zero, 2, 2, config, gen, keep=6).shape == (2, 2)
    assert plan(_zero, 6, 2, config, gen, keep=1).shape == (1, 2)


def _zero(actions: torch.Tensor) -> torch.Tensor:
    return actions.sum(dim=(0, 2)) * 0.0 + torch.arange(actions.shape[1], dtype=torch.float32)


def test_a_non_finite_cost_names_where_it_happened() -> None:
    config = CEMConfig(iterations=3, samples=4, elites=2, horizon=2)

    def nan_cost(actions: torch.Tensor) -> torch.Tensor:
        return torch.full((actions.shape[1],), float("nan"))

    with pytest.raises(PlanningError, match="wall episode 3 plan 1: iteration 0: 4 of 4"):
        plan(nan_cost, 2, 2, config, torch.Generator(), 1, "wall episode 3 plan 1")


def test_a_bad_budget_is_refused() -> None:
    with pytest.raises(PlanningError, match="at least 2 elites"):
        CEMConfig(iterations=1, samples=4, elites=1, horizon=2)
    with pytest.raises(PlanningError, match="elites 9"):
        CEMConfig(iterations=1, samples=4, elites=9, horizon=2)
