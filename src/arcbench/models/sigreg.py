"""SIGReg: the regulariser that keeps an end-to-end JEPA from collapsing (LeWorldModel, after
LeJEPA's Sketched Isotropic Gaussian Regularisation).

A batch of embeddings is pushed toward an isotropic standard Gaussian by testing random 1-D
projections of it for normality: each projection's empirical characteristic function is compared
with the standard normal's, phi(t) = exp(-t^2 / 2), by the Epps-Pulley statistic

    EP = N * integral over t of |phi_N(t) - phi(t)|^2 w(t) dt,   w(t) = exp(-t^2 / 2),

and the loss is its mean over the projections. The integrand is even in t, so the integral is
twice the one over [0, t_max], taken by the trapezoid rule on `knots` points (17 on [0, 3] as
the paper). A collapsed batch (every embedding the same) gives |phi_N| = 1 and a large statistic;
a Gaussian batch gives a statistic of order one whatever N. Cramer-Wold makes "every 1-D
projection is standard normal" equivalent to "the embedding is N(0, I)", so with enough random
directions the loss has no degenerate minimiser.
"""

from __future__ import annotations

import torch


def knots_and_weights(knots: int = 17, t_max: float = 3.0) -> tuple[torch.Tensor, torch.Tensor]:
    """The quadrature of the statistic: points t [K] on [0, t_max] and trapezoid weights [K]
    that already include the Gaussian window w(t) and the factor 2 of the even integrand."""
    t = torch.linspace(0.0, t_max, knots, dtype=torch.float64)
    trapezoid = torch.full((knots,), t_max / (knots - 1), dtype=torch.float64)
    trapezoid[[0, -1]] /= 2
    return t, 2.0 * trapezoid * torch.exp(-(t**2) / 2)


def epps_pulley(x: torch.Tensor, knots: int = 17, t_max: float = 3.0) -> torch.Tensor:
    """The Epps-Pulley statistic of each column of x [N, M] (M samples of size N) -> [M]."""
    t, weights = (v.to(x.dtype) for v in knots_and_weights(knots, t_max))
    tx = x[:, :, None] * t  # [N, M, K]
    real = torch.cos(tx).mean(0) - torch.exp(-(t**2) / 2)  # [M, K]
    imag = torch.sin(tx).mean(0)
    return x.shape[0] * ((real**2 + imag**2) * weights).sum(-1)


def sigreg(
    z: torch.Tensor,
    projections: int,
    generator: torch.Generator,
    knots: int = 17,
    t_max: float = 3.0,
) -> torch.Tensor:
    """The SIGReg loss of a batch of embeddings z [N, D]: the mean Epps-Pulley statistic of
    `projections` random unit directions, drawn from `generator` (fresh each step, so that over
    training every direction is tested)."""
    directions = torch.randn(z.shape[1], projections, generator=generator).to(z)
    directions = directions / directions.norm(dim=0, keepdim=True)
    return epps_pulley(z @ directions, knots, t_max).mean()
