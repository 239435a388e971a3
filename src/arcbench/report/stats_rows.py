"""The dataset-statistics table: our offline datasets beside the released DATA_STATS.

Apart from `arcbench.report.rows` because it reads no scores or costs: an edit to the audit
metrics must not rerun it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from arcbench.models.official import stats_comparison
from arcbench.report.writers import TexSpec

Rows = list[dict[str, Any]]


def data_stats_comparison(stats_files: dict[str, str], official: dict[str, Any]) -> Rows:
    """Per released env with a dataset: `arcbench.models.official.stats_comparison` of its
    `stats.json` against the configured DATA_STATS."""
    rows = []
    for env, stats_file in stats_files.items():
        ours = json.loads(Path(stats_file).read_text())
        rows += stats_comparison(ours, official, env)
    return rows


DATA_STATS_COMPARISON = TexSpec(
    [
        ("env", "Environment"),
        ("quantity", "Quantity"),
        ("dim", "Dim"),
        ("ours_mean", "Ours: mean"),
        ("ours_std", "Ours: std"),
        ("official_mean", "Released: mean"),
        ("official_std", "Released: std"),
        ("mean_offset_in_official_std", "Mean offset (released stds)"),
        ("std_ratio", "Std ratio"),
    ],
    "Our offline datasets' action (per env action) and proprio statistics beside the released "
    "normalisation statistics (DATA_STATS of facebookresearch/jepa-wms). The collection "
    "policies differ by design; a released model normalises our inputs with its own statistics.",
)
