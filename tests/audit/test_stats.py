"""Statistics against published numbers, exhaustive enumeration and scipy/statsmodels references."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy import stats as sstats

from arcbench.audit import stats


def test_mcnemar_reproduces_the_papers_masking_p_values() -> None:
    # Table 6: discordant pairs 44 / 4 (PointMaze) and 35 / 1 (Push-T)
    assert stats.mcnemar_exact(44, 4) == pytest.approx(1.51e-9, rel=5e-3)
    assert stats.mcnemar_exact(35, 1) == pytest.approx(1.08e-9, rel=5e-3)
    assert stats.mcnemar_exact(3, 3) == 1.0


def test_wilson_interval() -> None:
    lo, hi = stats.wilson_interval(129, 144)  # PointMaze k=1 success, 89.6 %
    z = sstats.norm.ppf(0.975)
    p, n = 129 / 144, 144
    centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / (1 + z**2 / n)
    assert (lo, hi) == pytest.approx((centre - half, centre + half), abs=1e-12)


def test_bootstrap_ci_is_seeded_and_covers_the_mean() -> None:
    values = np.random.default_rng(0).normal(1.0, 0.5, size=400)
    ci = stats.paired_bootstrap_ci(values, n_resamples=4000, seed=3)
    assert ci == stats.paired_bootstrap_ci(values, n_resamples=4000, seed=3)
    assert ci[0] < values.mean() < ci[1]
    se = values.std(ddof=1) / np.sqrt(values.size)
    assert ci[1] - ci[0] == pytest.approx(2 * 1.96 * se, rel=0.1)  # the normal-theory width


def test_permutation_test_matches_exhaustive_sign_flips() -> None:
    a = np.array([1.2, 0.4, 2.2, 0.9, 1.7, 0.3, 1.1])
    b = np.array([0.9, 0.6, 1.0, 0.2, 1.5, 0.5, 0.1])
    d = a - b
    flips = np.array(list(itertools.product([-1, 1], repeat=d.size)))
    null = (flips * d).mean(axis=1)
    exact = np.mean(np.abs(null) >= abs(d.mean()) - 1e-12)
    assert stats.permutation_test(a, b, n_resamples=10_000) == pytest.approx(exact, abs=1e-12)


def test_wilcoxon_and_seeds_positive() -> None:
    rng = np.random.default_rng(1)
    a, b = rng.normal(1, 1, 50), rng.normal(0, 1, 50)
    assert stats.wilcoxon(a, b) == pytest.approx(sstats.wilcoxon(a, b).pvalue)
    regrets = np.concatenate([rng.uniform(0.1, 0.5, 40), rng.normal(0, 0.2, 40)])
    seeds = np.repeat([0, 1], 40)
    assert stats.seeds_positive(regrets, seeds, n_resamples=2000) == (1, 2)


@pytest.mark.parametrize("level", [0.95, 0.8, 0.4])
def test_seed_bootstrap_is_the_exact_enumeration_of_every_resample(level: float) -> None:
    """Against all n^n ordered resamples of a hand-built case (4 seeds: 256, equally likely)."""
    rates = np.array([0.25, 0.5, 0.0, 0.75])
    resamples = [rates[list(r)].mean() for r in itertools.product(range(4), repeat=4)]
    alpha = (1 - level) / 2
    lo, hi = np.quantile(resamples, [alpha, 1 - alpha], method="inverted_cdf")
    mean, got_lo, got_hi = stats.seed_bootstrap_interval(rates, level)
    assert mean == 0.375 and (got_lo, got_hi) == (pytest.approx(lo), pytest.approx(hi))


def test_seed_bootstrap_by_hand_on_two_seeds() -> None:
    # multisets {0,0} (1/4, mean 0), {0,1} (1/2, mean 0.5), {1,1} (1/4, mean 1)
    assert stats.seed_bootstrap_interval(np.array([0.0, 1.0]), 0.95) == (0.5, 0.0, 1.0)
    assert stats.seed_bootstrap_interval(np.array([0.0, 1.0]), 0.4) == (0.5, 0.5, 0.5)
