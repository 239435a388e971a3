"""results/summary.md: every paper item with ours beside the paper's, stamped, reproducible."""

from __future__ import annotations

import csv

import pytest
from conftest import Workflow

from arcbench.infra.store import sha256_file
from arcbench.report.summary import summary

COMPARISON = """table,paper_source,env,row,metric,paper,ours,paper_model,our_model
official_audits,Table 2 (tab:official_audits),pusht,,wrong_rate,0.968,1,official release,local + official_l2
masking,Table 6 (tab:masking),pointmaze,local,k1,129/144,3/6,official release,local
maze_mirage,Section 4.1 text,wall,,strong_mirage_rate,0.25,0|1,official release,local
official_audits,Section 4.1 text,pusht,,hit@1,0.032,0,official release,local
"""


def test_a_section_per_paper_item_with_its_tables_code_and_cells() -> None:
    text = summary(COMPARISON, "smoke", "c" * 64, {"official_audits": "f1", "masking": "f2"})
    assert "- scale: `smoke`" in text and f"`{'c' * 64}`" in text
    assert "paper items: 3; cells compared: 4" in text
    sections = [line for line in text.splitlines() if line.startswith("## ")]
    assert sections == [
        "## Table 2 (tab:official_audits)",
        "## Table 6 (tab:masking)",
        "## Section 4.1 text",
    ]
    assert "- `results/tables/masking.csv`, code `f2`" in text
    assert "- `results/tables/maze_mirage.csv`, code `-`" in text  # no record named: a dash
    assert "| pointmaze | local | k1 | 129/144 | 3/6 |" in text
    assert "| wall | - | strong_mirage_rate | 0.25 | 0\\|1 |" in text


@pytest.mark.smoke
def test_the_smoke_summary_holds_every_paper_item_and_rebuilds_to_the_same_bytes(
    smoke: Workflow,
) -> None:
    path = smoke.workdir / "results/summary.md"
    text = path.read_text()
    with open(smoke.workdir / "results/tables/paper_comparison.csv") as f:
        sources = {row["paper_source"] for row in csv.DictReader(f)}
    assert {line[3:] for line in text.splitlines() if line.startswith("## ")} == sources
    for item in ("Table 2", "Table 3", "Table 4", "Table 5", "Table 6", "Table 7"):
        assert any(s.startswith(item) for s in sources), item
    assert "- scale: `smoke`" in text
    before = sha256_file(path)
    smoke.snakemake("--force", "results/summary.md")
    assert sha256_file(path) == before
