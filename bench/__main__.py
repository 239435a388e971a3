"""Run every benchmark module in bench/ and print one table of ratios."""

from __future__ import annotations

import importlib
import pkgutil
import sys
from pathlib import Path


def main() -> int:
    folder = Path(__file__).parent
    rows: list[tuple[str, str, float, float, str]] = []
    for info in sorted(pkgutil.iter_modules([str(folder)]), key=lambda i: i.name):
        if not info.name.startswith("bench_"):
            continue
        module = importlib.import_module(f"bench.{info.name}")
        rows.extend(module.run())
    print_rows(rows)
    return 0


def print_rows(rows: list[tuple[str, str, float, float, str]]) -> None:
    """One table: each benchmark's rate, the limit it is measured against, and their ratio."""
    print(f"{'benchmark':<38} {'ours':>14} {'raw limit':>14} {'ratio':>7}  unit")
    for name, unit, ours, raw, note in rows:
        print(f"{name:<38} {ours:>14.1f} {raw:>14.1f} {ours / raw:>7.3f}  {unit} {note}")


if __name__ == "__main__":
    sys.exit(main())
