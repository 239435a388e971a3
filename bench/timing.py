"""Timing on a noisy machine: rates compared with each other are measured in turn, the best of
each kept.

On this 2-core VM the same work runs up to 3x slower for seconds at a time (a U-maze pool's
execution measured 1.9 to 6.3 ms minutes apart; the planner's overhead, measured after the raw
unroll's best-of-3, 0% to 21% between runs). Timing one side after the other lets such a spell
fall on one side only; calling them in turn, for a while, lets each side's best escape it.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

REPEATS = 3


def rate_of(items: int, work: Callable[[], object]) -> Callable[[], float]:
    """A timer: one call of `work`, as items per second."""

    def timer() -> float:
        start = time.perf_counter()
        work()
        return items / (time.perf_counter() - start)

    return timer


def best_rates(
    timers: Sequence[Callable[[], float]],
    seconds: float = 0.0,
    at_least: int = REPEATS,
    warm_up: bool = True,
) -> list[float]:
    """The best rate of each timer, calling them in turn until each ran `at_least` times and
    `seconds` have passed; with `warm_up`, each is first called once untimed (allocations and
    lazy initialisation are not the rate)."""
    if warm_up:
        for timer in timers:
            timer()
    best = [0.0] * len(timers)
    start, rounds = time.perf_counter(), 0
    while rounds < at_least or time.perf_counter() - start < seconds:
        best = [max(b, timer()) for b, timer in zip(best, timers, strict=True)]
        rounds += 1
    return best


def best_rate(items: int, work: Callable[[], object]) -> float:
    """items / s of `work` alone, warmed up once, best of REPEATS."""
    return best_rates([rate_of(items, work)])[0]
