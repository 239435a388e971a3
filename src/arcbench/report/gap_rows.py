"""The rows of the closed-loop gap table (`closed_loop_gap`, the paper's section 5.2), from each
planner's episodes (`results/closed_loop/gap/{env}/{model}/{planner}/episodes.parquet`)."""

from __future__ import annotations

from typing import Any

from arcbench.audit.closed_loop_gap import gap_rows
from arcbench.formats import tables
from arcbench.report.writers import TexSpec

Entry = dict[str, Any]


def closed_loop_gap(entries: list[Entry], settings: dict[str, Any]) -> list[dict[str, Any]]:
    """Per env x model (in the entries' order: the stand-in's rows before another family's), a
    row per planner against raw CEM on the same episodes."""
    groups: dict[tuple[str, str], dict[str, Any]] = {}
    for e in entries:
        frame = tables.read("gap_episodes", e["episodes"]).to_pandas()
        groups.setdefault((e["env"], e["model"]), {})[e["planner"]] = frame
    return [
        {"env": env, "model": model, **row}
        for (env, model), frames in groups.items()
        for row in gap_rows(frames, settings["level"])
    ]


def _cells(row: dict[str, Any]) -> dict[str, str]:
    n = row["episodes"]
    paired = row["method"] != tables.RAW_PLANNER
    return {
        "success": f"{row['successes']}/{n} ({100 * row['rate']:.1f}\\%)",
        "raw": f"{row['raw_successes']}/{n}" if paired else "",
        "discordant": (
            f"{row['discordant_planner_only']} / {row['discordant_raw_only']}" if paired else ""
        ),
        "p": f"{row['mcnemar_p']:.3g}" if paired else "",
        "rho": f"{row['spearman_mean']:.3f}",
        "agree": f"{row['argmin_agreement_pct']:.1f}\\% ({row['argmin_chance_pct']:.1f}\\%)",
    }


CLOSED_LOOP_GAP = TexSpec(
    [
        ("env", "Environment"),
        ("method", "Planner"),
        ("weight", "Probe weight"),
        ("success", "Success"),
        ("raw", "Raw CEM, same episodes"),
        ("discordant", "Discordant (planner / raw)"),
        ("p", "McNemar $p$"),
        ("rho", "Online Spearman"),
        ("agree", "Argmin agreement (chance)"),
    ],
    "The fixed-candidate-to-closed-loop gap: the action-only probe in the CEM loop (pure, and "
    "mixed into the raw objective after per-set standardisation) against raw CEM on the same "
    "paired episodes at $k=1$; Spearman and argmin agreement of the probe's and the world "
    "model's costs over every online-sampled candidate set.",
    _cells,
)
