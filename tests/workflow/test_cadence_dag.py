"""The encoder-swap cadence audit in the smoke DAG: every backbone's episodes, Table 7 with
seed-level intervals, Figure 6, the leakage audit of the planner's jobs, exact replays."""

from __future__ import annotations

import json

import pandas as pd
import pytest
from conftest import Workflow

pytestmark = pytest.mark.smoke


def test_the_cadence_table_has_every_backbone_with_seed_level_intervals(smoke: Workflow) -> None:
    table = pd.read_csv(smoke.workdir / "results/tables/vjepa_masking.csv")
    assert set(zip(table["env"], table["backbone"], strict=True)) == {
        (env, b) for env in ("pusht", "metaworld") for b in ("dinov2", "vjepa", "random")
    }
    assert (table["seeds"] == 2).all() and (table["k1_episodes"] == 2).all()
    for k in (1, 6):
        assert ((table[f"k{k}_ci_low"] <= table[f"k{k}_rate"])
                & (table[f"k{k}_rate"] <= table[f"k{k}_ci_high"])).all()  # fmt: skip
    assert table["ratio"].isna().eq(table["degenerate"]).all()
    tex = (smoke.workdir / "results/tables/vjepa_masking.tex").read_text()
    assert "seed-level" in tex
    assert (smoke.workdir / "results/figures/vjepa_replan_k.pdf").stat().st_size > 0


def test_cadence_episodes_are_paired_and_pass_the_leakage_audit(smoke: Workflow) -> None:
    base = smoke.workdir / "results/closed_loop/cadence"
    episodes = pd.read_parquet(base / "metaworld/local_vjepa/episodes.parquet")
    assert set(episodes["k"]) == {1, 6} and set(episodes["seed"]) == {200, 201}
    assert {sum(s) for s in episodes["plan_steps"]} == {100}  # the MetaWorld route
    for env in ("pusht", "metaworld"):
        report = json.loads(
            (smoke.workdir / f"results/audits/leakage/cadence/{env}.json").read_text()
        )
        assert report["ok"] and report["checked_jobs"] == 3 * 2  # backbones x seeds
        assert {j["job"].split("[")[0] for j in report["jobs"]} == {"cadence_episodes"}


def test_cadence_episodes_replay_exactly(smoke: Workflow) -> None:
    proc = smoke.arcbench("replay", "--env", "pusht", "--model", "local_random", "--study",
                          "cadence", "--config", str(smoke.repo / "config.yaml"))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "replayed 4 episode(s) of pusht/local_random: 0 differ" in proc.stdout
