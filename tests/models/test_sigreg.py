"""SIGReg: its quadrature against an independent integration of the Epps-Pulley statistic, and
what it says of Gaussian and of collapsed embeddings."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from scipy import integrate

from arcbench.models.sigreg import epps_pulley, knots_and_weights, sigreg


def _by_quad(x: np.ndarray, t_max: float) -> float:
    """N * integral over [-t_max, t_max] of |phi_N(t) - exp(-t^2/2)|^2 exp(-t^2/2), by scipy's
    adaptive quadrature (nothing shared with the trapezoid rule under test)."""

    def integrand(t: float) -> float:
        real = np.cos(t * x).mean() - math.exp(-(t**2) / 2)
        imag = np.sin(t * x).mean()
        return (real**2 + imag**2) * math.exp(-(t**2) / 2)

    value, _ = integrate.quad(integrand, -t_max, t_max, limit=200)
    return len(x) * value


def _closed_form(x: np.ndarray) -> float:
    """The same statistic over the whole real line, in closed form (Gaussian integrals)."""
    n, d = len(x), x[:, None] - x[None, :]
    return n * (
        math.sqrt(2 * math.pi) * np.exp(-(d**2) / 2).mean()
        - 2 * math.sqrt(math.pi) * np.exp(-(x**2) / 4).mean()
        + math.sqrt(2 * math.pi / 3)
    )


@pytest.mark.parametrize("shift", [0.0, 0.7])
def test_quadrature_matches_an_independent_integration(shift: float) -> None:
    x = np.random.default_rng(1).normal(size=256) * 1.3 + shift
    ours = float(epps_pulley(torch.from_numpy(x)[:, None], knots=257, t_max=3.0)[0])
    assert ours == pytest.approx(_by_quad(x, 3.0), rel=1e-4)
    # 17 knots on [0, 3] (the paper's) stay close to the whole-line value
    ours_17 = float(epps_pulley(torch.from_numpy(x)[:, None])[0])
    assert ours_17 == pytest.approx(_closed_form(x), rel=0.05)


def test_weights_integrate_the_gaussian_window() -> None:
    t, w = knots_and_weights(257, 6.0)
    assert float(w.sum()) == pytest.approx(math.sqrt(2 * math.pi), rel=1e-6)
    assert t[0] == 0 and t[-1] == 6.0


def test_gaussian_is_small_collapsed_and_scaled_are_large() -> None:
    gen = torch.Generator().manual_seed(0)
    z = torch.randn(512, 32, generator=torch.Generator().manual_seed(2))
    gaussian = float(sigreg(z, 128, gen))
    collapsed = float(sigreg(torch.ones(512, 32) * 0.3, 128, gen))
    shrunk = float(sigreg(z * 0.1, 128, gen))
    # under normality N * |phi_N - phi|^2 has mean 1 - phi(t)^2: the statistic's expectation is
    # sqrt(2 pi) - sqrt(2 pi / 3) ~ 1.06 on the whole line, whatever N
    assert gaussian == pytest.approx(math.sqrt(2 * math.pi) - math.sqrt(2 * math.pi / 3), rel=0.3)
    assert collapsed > 100 * gaussian
    assert shrunk > 100 * gaussian


def test_gradient_pulls_a_shrunk_batch_toward_unit_scale() -> None:
    z = (torch.randn(256, 8, generator=torch.Generator().manual_seed(3)) * 0.2).requires_grad_()
    sigreg(z, 64, torch.Generator().manual_seed(4)).backward()
    # descending the loss moves every embedding outward (the batch is too narrow)
    assert float((z.grad * z.detach()).sum()) < 0
