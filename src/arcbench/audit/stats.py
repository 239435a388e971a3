"""Uncertainty and tests on plain arrays and counts, so each can be checked against published numbers.

- `paired_bootstrap_ci`: percentile CI of the mean of anchor-level (paired) differences, or of any
  per-anchor quantity (pass the values themselves); seeded, vectorised resampling.
- `permutation_test`: paired sign-flip permutation test of mean(a - b), via scipy.
- `wilcoxon`: Wilcoxon signed-rank test of paired samples, via scipy.
- `mcnemar_exact`: exact two-sided McNemar test from the discordant counts, via statsmodels.
- `wilson_interval`: Wilson score interval of a proportion, via statsmodels.
- `seeds_positive`: how many seeds have a mean top-1 regret whose bootstrap CI excludes 0.
- `seed_bootstrap_interval`: the percentile bootstrap of a mean over a few seeds, enumerated
  exactly (every resample multiset with its multinomial weight) instead of sampled.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from scipy import stats as sstats
from statsmodels.stats.contingency_tables import mcnemar
from statsmodels.stats.proportion import proportion_confint


def paired_bootstrap_ci(
    diffs: np.ndarray, level: float = 0.95, n_resamples: int = 10_000, seed: int = 0
) -> tuple[float, float]:
    """Percentile bootstrap CI of mean(diffs), resampling anchors with replacement."""
    diffs = np.asarray(diffs, dtype=float)
    if diffs.size == 0:
        raise ValueError("paired_bootstrap_ci needs at least one value")
    rng = np.random.default_rng(seed)
    means = np.empty(n_resamples)
    for lo in range(0, n_resamples, 1000):  # bounded memory: 1000 resamples at a time
        hi = min(n_resamples, lo + 1000)
        means[lo:hi] = diffs[rng.integers(0, diffs.size, size=(hi - lo, diffs.size))].mean(axis=1)
    alpha = (1 - level) / 2
    low, high = np.quantile(means, [alpha, 1 - alpha])
    return float(low), float(high)


def permutation_test(
    a: np.ndarray, b: np.ndarray, n_resamples: int = 10_000, seed: int = 0
) -> float:
    """Two-sided p of mean(a - b) under random sign flips of the paired differences (exact
    enumeration when 2**n <= n_resamples)."""
    diffs = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    result = sstats.permutation_test(
        (diffs,),
        lambda d, axis: np.mean(d, axis=axis),
        permutation_type="samples",
        vectorized=True,
        n_resamples=n_resamples,
        alternative="two-sided",
        rng=np.random.default_rng(seed),
    )
    return float(result.pvalue)


def wilcoxon(a: np.ndarray, b: np.ndarray) -> float:
    """Two-sided p of the Wilcoxon signed-rank test (zero differences dropped, as 'wilcox')."""
    return float(sstats.wilcoxon(a, b, zero_method="wilcox", alternative="two-sided").pvalue)


def mcnemar_exact(b: int, c: int) -> float:
    """Two-sided exact McNemar p from the discordant counts b and c (binomial, p = 1/2)."""
    return float(mcnemar([[0, b], [c, 0]], exact=True).pvalue)


def wilson_interval(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Wilson score interval for k successes out of n."""
    lo, hi = proportion_confint(k, n, alpha=1 - level, method="wilson")
    # the bounds at 0 and n successes are exactly 0 and 1; the formula's rounding leaves 3e-17
    return (0.0 if k == 0 else float(lo)), (1.0 if k == n else float(hi))


def seeds_positive(
    regrets: np.ndarray,
    seeds: np.ndarray,
    level: float = 0.95,
    n_resamples: int = 10_000,
    seed: int = 0,
) -> tuple[int, int]:
    """(seeds whose mean top-1 regret has a bootstrap CI strictly above 0, number of seeds)."""
    regrets, seeds = np.asarray(regrets, dtype=float), np.asarray(seeds)
    unique = np.unique(seeds)
    positive = sum(
        paired_bootstrap_ci(regrets[seeds == s], level, n_resamples, seed)[0] > 0 for s in unique
    )
    return int(positive), len(unique)


MAX_EXACT_SEEDS = 10  # C(19, 10) = 92,378 resample multisets; beyond, enumeration gets slow


def seed_bootstrap_interval(rates: np.ndarray, level: float = 0.95) -> tuple[float, float, float]:
    """(mean, low, high) of the mean of per-seed values (success rates) and its percentile
    bootstrap interval over seeds, exact: with n seeds every one of the C(2n - 1, n) resample
    multisets is enumerated with its multinomial weight n! / prod(c_i!) / n^n (5 seeds: 126),
    so the interval has no Monte Carlo error. The resample means are discrete, so the
    percentiles are of the inverted CDF (the smallest mean whose cumulative weight reaches the
    level), as `np.quantile(method="inverted_cdf")` over all n^n ordered resamples."""
    rates = np.asarray(rates, dtype=float)
    n = rates.size
    if not 1 <= n <= MAX_EXACT_SEEDS:
        raise ValueError(
            f"seed_bootstrap_interval: {n} seeds; exact enumeration needs 1..{MAX_EXACT_SEEDS}"
        )
    means, weights = [], []
    for combo in itertools.combinations_with_replacement(range(n), n):
        counts = np.bincount(combo, minlength=n)
        weights.append(math.factorial(n) / math.prod(math.factorial(c) for c in counts) / n**n)
        means.append(float(counts @ rates) / n)
    order = np.argsort(means, kind="stable")
    means_sorted, cum = np.asarray(means)[order], np.cumsum(np.asarray(weights)[order])
    alpha = (1 - level) / 2

    def percentile(q: float) -> float:
        return float(means_sorted[np.searchsorted(cum, q - 1e-12)])

    return float(rates.mean()), percentile(alpha), percentile(1 - alpha)
