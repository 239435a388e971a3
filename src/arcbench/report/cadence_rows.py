"""The rows of the encoder-swap cadence audit: Table 7 (`vjepa_masking`, drawn as Figure 6,
`vjepa_replan_k`), from each env x backbone's episodes
(`results/closed_loop/cadence/{env}/{model}/episodes.parquet`)."""

from __future__ import annotations

from typing import Any

from arcbench.audit.cadence import cadence_row
from arcbench.formats import tables
from arcbench.report.writers import TexSpec

Entry = dict[str, Any]


def vjepa_masking(entries: list[Entry], settings: dict[str, Any]) -> list[dict[str, Any]]:
    """Table 7: per env x backbone, k=1 and k=6 success with seed-level intervals."""
    rows = []
    for e in entries:
        frame = tables.read("episodes", e["episodes"]).to_pandas()
        row = cadence_row(frame, settings["level"], settings["floor"])
        rows.append(
            {
                "env": e["env"],
                "backbone": e["backbone"],
                "backbone_label": e["label"],
                "key": e["key"],  # the paper rows it is compared with
                "model": e["model"],
                **row,
            }
        )
    return rows


def _cells(row: dict[str, Any]) -> dict[str, str]:
    def cell(k: int) -> str:
        rate, lo, hi = (100 * row[f"k{k}_{c}"] for c in ("rate", "ci_low", "ci_high"))
        return (
            f"{row[f'k{k}_success']}/{row[f'k{k}_episodes']} ({rate:.1f}\\%) [{lo:.1f}, {hi:.1f}]"
        )

    return {
        "k1": cell(1),
        "k6": cell(6),
        "ratio_cell": "degenerate" if row["degenerate"] else f"{row['ratio']:.2f}$\\times$",
    }


VJEPA_MASKING = TexSpec(
    [
        ("env", "Environment"),
        ("backbone_label", "Backbone"),
        ("k1", "$k=1$ success [95\\% CI]"),
        ("k6", "$k=6$ success [95\\% CI]"),
        ("ratio_cell", "Ratio"),
    ],
    "Encoder-swap closed-loop cadence: each frozen backbone (a local stand-in, or a released "
    "encoder under a predictor trained in this DAG) with predictor, objective and CEM "
    "budget fixed; intervals are seed-level (exact percentile bootstrap over seeds of the "
    "per-seed success rates), not per-episode McNemar intervals.",
    _cells,
)
