"""Run every benchmark module in bench/, print one table of ratios and write them, with the host
and commit, to results/bench/bench.json (bench.record)."""

from __future__ import annotations

import importlib
import pkgutil
import sys
from pathlib import Path

from bench import record


def main() -> int:
    folder = Path(__file__).parent
    rows: list[tuple[str, str, float, float, str]] = []
    for info in sorted(pkgutil.iter_modules([str(folder)]), key=lambda i: i.name):
        if not info.name.startswith("bench_"):
            continue
        module = importlib.import_module(f"bench.{info.name}")
        rows.extend(module.run())
    print_rows(rows)
    print(f"written: {record.save('main', rows, goal_of)}")
    return 0


# The ratio each benchmark must reach (ours / its raw limit), by name or name prefix; rows not
# named here are measurements to read, not goals (speed-ups, batching, overhead in %).
GOALS = {
    "true-cost execution": 0.8,
    "store put": 0.8,
    "scoring (batched)": 0.9,
    "scoring (batched) vs compute bound": 0.5,
    "planner (CEM) unrolls": 0.9,
    "lewm plan vs stand-in plan": 10.0,
}


def goal_of(name: str) -> float | None:
    """The goal of a benchmark: its own entry, else the longest prefix that names it."""
    keys = [k for k in GOALS if name == k or name.startswith(k + ":") or name.startswith(k + " (")]
    return GOALS[max(keys, key=len)] if keys else None


def print_rows(rows: list[tuple[str, str, float, float, str]]) -> None:
    """One table: each benchmark's rate, the limit it is measured against, their ratio, and
    the ratio's goal with whether this run met it."""
    print(f"{'benchmark':<38} {'ours':>14} {'raw limit':>14} {'ratio':>7} {'goal':>6}       unit")
    for name, unit, ours, raw, note in rows:
        goal = goal_of(name)
        ratio = ours / raw
        verdict = "" if goal is None else ("met " if ratio >= goal else "MISS")
        shown = "" if goal is None else f">={goal:.1f}"
        print(
            f"{name:<38} {ours:>14.1f} {raw:>14.1f} {ratio:>7.3f} {shown:>6} {verdict:<4}  {unit} {note}"
        )


if __name__ == "__main__":
    sys.exit(main())
