"""Result tables as files: deterministic CSV and booktabs LaTeX from a list of row dicts."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd


def to_csv(rows: list[dict[str, Any]]) -> bytes:
    """Deterministic CSV (fixed column order, 6 significant digits)."""
    return pd.DataFrame(rows).to_csv(index=False, float_format="%.6g", lineterminator="\n").encode()


def to_tex(rows: list[dict[str, Any]], columns: list[tuple[str, str]], caption: str) -> bytes:
    """A booktabs table of the given (key, header) columns."""

    def cell(value: Any) -> str:
        if isinstance(value, float | np.floating):
            return f"{value:.3f}"
        return str(value).replace("_", r"\_")

    lines = [
        r"\begin{table}[t]",
        r"\centering",
        rf"\caption{{{caption}}}",
        r"\begin{tabular}{" + "l" * len(columns) + "}",
        r"\toprule",
        " & ".join(h for _, h in columns) + r" \\",
        r"\midrule",
        *(" & ".join(cell(row[k]) for k, _ in columns) + r" \\" for row in rows),
        r"\bottomrule",
        r"\end{tabular}",
        r"\end{table}",
    ]
    return ("\n".join(lines) + "\n").encode()


@dataclass(frozen=True)
class TexSpec:
    """How a result table is typeset: its (key, header) columns, caption, and the display-only
    cells (e.g. `mean [lo, hi]`) computed from a row for the TeX, never for the CSV."""

    columns: list[tuple[str, str]]
    caption: str
    cells: Callable[[dict[str, Any]], dict[str, Any]] | None = None


def table_bytes(rows: list[dict[str, Any]], spec: TexSpec) -> tuple[bytes, bytes]:
    """The CSV (every key, full precision up to 6 significant digits) and the TeX of a table."""
    shown = [{**row, **spec.cells(row)} for row in rows] if spec.cells else rows
    return to_csv(rows), to_tex(shown, spec.columns, spec.caption)


def write_table(job: Any, outputs: Any, rows: list[dict[str, Any]], spec: TexSpec) -> None:
    """Write a table pair through a job (`arcbench.infra.job.Job`) to its `csv` and `tex`
    outputs. It lives here, not on `Job`, so that the code that decides the bytes is in the
    fingerprint of every rule that writes a table (the fingerprint skips `arcbench.infra`)."""
    csv, tex = table_bytes(rows, spec)
    job.write_bytes(outputs.csv, csv)
    job.write_bytes(outputs.tex, tex)
