"""The closed-loop gap in the smoke DAG: every planner's row against raw CEM, raw CEM repeating
the masking study's k=1 episodes exactly, and the probe's jobs reading train costs only."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from conftest import Workflow

pytestmark = pytest.mark.smoke

PLANNERS = ("raw", "mix25", "mix50", "probe")
FAMILIES = ("local", "lewm")  # closed_loop.local_families


def test_the_gap_table_pairs_every_planner_with_raw_cem(smoke: Workflow) -> None:
    table = pd.read_csv(smoke.workdir / "results/tables/closed_loop_gap.csv")
    assert list(zip(table["model"], table["method"], strict=True)) == [
        (model, planner) for model in FAMILIES for planner in PLANNERS
    ]
    assert list(table["weight"]) == [0.0, 0.25, 0.5, 1.0] * len(FAMILIES)
    assert (table["episodes"] == 2).all() and (table["seeds"] == 2).all()
    assert table["raw_successes"].isna().tolist() == [True, False, False, False] * len(FAMILIES)
    assert (table["iterations"] == 2 * 6 * 2).all()  # episodes x plans at k=1 x iterations
    assert table["spearman_mean"].between(-1, 1).all()
    assert table["argmin_agreement_pct"].between(0, 100).all()
    tex = (smoke.workdir / "results/tables/closed_loop_gap.tex").read_text()
    assert "Argmin agreement" in tex and "probe" in tex


@pytest.mark.parametrize("model", FAMILIES)
def test_raw_cem_is_the_masking_studys_k1_episodes(smoke: Workflow, model: str) -> None:
    base = smoke.workdir / "results/closed_loop"
    raw = pd.read_parquet(base / f"gap/pointmaze/{model}/raw/episodes.parquet")
    masking = pd.read_parquet(base / f"masking/pointmaze/{model}/episodes.parquet")
    row_of = {(s, e): i for i, (s, e, k) in enumerate(
        zip(masking["seed"], masking["episode"], masking["k"], strict=True)) if k == 1}  # fmt: skip
    rows = [row_of[key] for key in zip(raw["seed"], raw["episode"], strict=True)]
    assert (raw["final_cost"].to_numpy() == masking["final_cost"].to_numpy()[rows]).all()
    ours = np.load(base / f"gap/pointmaze/{model}/raw/trajectories.npz")["states"]
    theirs = np.load(base / f"masking/pointmaze/{model}/trajectories.npz")["states"][rows]
    assert ours.tobytes() == theirs.tobytes()


def test_the_gap_probe_reads_train_costs_only(smoke: Workflow) -> None:
    report = json.loads((smoke.workdir / "results/audits/leakage/gap/pointmaze.json").read_text())
    assert report["ok"] and report["checked_jobs"] == 1 + len(PLANNERS) * len(FAMILIES)
    [probe] = [j for j in report["jobs"] if j["job"].startswith("gap_probe[")]
    costs = [e for e in probe["opened"] if e["role"] == "costs"]
    assert [(e["split"], e["path"]) for e in costs] == [
        ("train", "results/candidates/pointmaze/train/costs.parquet")
    ]
    for job in report["jobs"]:
        assert job["costs_allowed_splits"] == ["train"]
        assert {e.get("split") for e in job["opened"]} <= {"train", None}


def test_gap_episodes_replay_exactly(smoke: Workflow) -> None:
    proc = smoke.arcbench("replay", "--env", "pointmaze", "--study", "gap", "--planner", "mix25",
                          "--config", str(smoke.repo / "config.yaml"))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "replayed 2 episode(s) of pointmaze/local: 0 differ" in proc.stdout
