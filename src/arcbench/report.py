"""Result tables as files: deterministic CSV and booktabs LaTeX from a list of row dicts."""

from __future__ import annotations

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
