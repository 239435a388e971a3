"""Each report page states this run's scale and counts before the paper's caption."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from arcbench.report.run_notes import NOTES, run_note
from arcbench.report.sections import PAGES

CONFIG = yaml.safe_load((Path(__file__).parents[2] / "config.yaml").read_text())


def _at(scale: str) -> dict:
    config = copy.deepcopy(CONFIG)
    config["scale"] = scale
    return config


def test_every_page_has_a_note_at_every_scale() -> None:
    assert set(NOTES) == {page.page for page in PAGES}
    for scale in CONFIG["scales"]:
        for page in PAGES:
            assert run_note(page.page, _at(scale)).startswith(f"This run ({scale} scale): ")


def test_a_smoke_table_6_states_its_own_counts_not_the_papers() -> None:
    note = run_note("masking", _at("smoke"))
    assert "2 seeds x paired episodes per seed (pointmaze 1, pusht 1, wall 1, metaworld 1)" in note
    assert "48" not in note and "families: local, lewm" in note
    paper = run_note("masking", _at("paper"))
    assert "3 seeds" in paper and "pointmaze 48" in paper


def test_the_note_follows_the_config() -> None:
    config = _at("default")
    config["scales"]["default"]["pools"]["pusht"]["test"]["anchors"] = 7
    config["models"] = "official"
    note = run_note("official_audits", config)
    assert "pusht 7 x 2 seeds" in note and "the released checkpoints" in note
    with pytest.raises(KeyError, match="no run note"):
        run_note("no_such_page", config)
