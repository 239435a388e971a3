"""The end-to-end JEPA in the smoke DAG: trained, scored under the leakage audit, audited as
Table 2, planned in the closed loop, its development episodes beside the oracle, its data
drawn apart from every pool and episode, and an edit to its module rerunning its chain only."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from conftest import SMOKE_TARGETS, Workflow, reruns_after_edit, scheduled_jobs

from arcbench.infra.config import load_yaml

pytestmark = pytest.mark.smoke
SCORED = ("pusht", "metaworld", "pointmaze", "wall")


def test_lewm_is_trained_and_audited_as_table_2(smoke: Workflow) -> None:
    audits = pd.read_csv(smoke.workdir / "results/tables/lewm_audits.csv")
    assert list(audits["env"]) == list(SCORED) * 2  # official_l2, then the visual-only row
    assert audits["model"].str.startswith("lewm (trained locally in this DAG").all()
    assert (
        list(audits["model"].str.rsplit(" + ", n=1).str[1])
        == ["official_l2"] * 4 + ["visual_l2"] * 4
    )
    for env in SCORED:
        report = json.loads(
            (smoke.workdir / f"results/models/{env}/lewm/training.json").read_text()
        )
        assert report["val_trajectories"] >= 1 and np.isfinite(report["val_latent_mse_1"])
        leakage = json.loads(
            (smoke.workdir / f"results/audits/leakage/lewm/{env}.json").read_text()
        )
        assert leakage["ok"] and leakage["checked_jobs"] == 1  # its score job, traced
        opened = {e["role"] for job in leakage["jobs"] for e in job["opened"]}
        assert {"anchors", "candidates", "model"} <= opened and "costs" not in opened


def test_development_episodes_sit_beside_the_oracle(smoke: Workflow) -> None:
    table = pd.read_csv(smoke.workdir / "results/tables/lewm_development.csv")
    runs = table[table["kind"] != "floor"]
    assert set(zip(runs["model"], runs["objective"], strict=True)) == {
        ("lewm", "official_l2"),
        ("lewm", "simulator"),
        ("lewm", "visual_l2"),
        ("proprio_only", "proprio_l2"),
    }  # every objective of the list, the control, the oracle once (in the primary job)
    assert set(runs["k"]) == {1} and set(runs["budget"]) == {"masking"}
    floors = table[table["kind"] == "floor"]
    assert set(floors["objective"]) == {"zero_action", "random_action"}
    assert set(zip(floors["budget"], floors["k"], strict=True)) == {("floor", 0)}
    per_env = table.groupby(["env", "model", "objective"])["episodes"].first()
    assert per_env.nunique() == 1  # the floors ran the development episodes too
    config = load_yaml(smoke.repo / "config.yaml")
    episodes = pd.read_parquet(
        smoke.workdir / "results/closed_loop/development/pointmaze/lewm/episodes.parquet"
    )
    assert set(episodes["seed"]) == {config["lewm"]["dev_seed"]}


def test_its_data_is_drawn_apart_from_every_pool_and_episode(smoke: Workflow) -> None:
    """No start state of the lewm dataset is a start of a pool anchor, of a closed-loop
    episode of either family, or of the stand-ins' dataset. (The development episodes are the
    closed-loop episodes' draw on a seed of their own, which their job checks is disjoint.)"""
    work = smoke.workdir
    for env in SCORED:
        starts = np.load(work / f"results/datasets/{env}/lewm/data.npz")["states"][:, 0]
        others = [np.load(work / f"results/datasets/{env}/data.npz")["states"][:, 0]]
        anchors = pd.read_parquet(work / f"results/candidates/{env}/test/anchors.parquet")
        others.append(np.stack(anchors["start"]))
        for study in ("masking/{env}/local", "masking/{env}/lewm"):
            episodes = pd.read_parquet(
                work / f"results/closed_loop/{study.format(env=env)}/episodes.parquet"
            )
            others.append(np.stack(episodes["start"]))
        seen = {row.tobytes() for block in others for row in np.asarray(block, dtype=np.float64)}
        assert not any(row.tobytes() in seen for row in starts.astype(np.float64)), env


def test_an_edit_to_the_family_reruns_its_chain_and_no_stand_in_job(smoke: Workflow) -> None:
    assert scheduled_jobs(smoke.snakemake("-n", *SMOKE_TARGETS).stdout) == {}
    config = load_yaml(smoke.repo / "config.yaml")
    envs, diagnosed = (
        len(config["closed_loop"]["envs"]),
        len(config["closed_loop"]["diagnosis_envs"]),
    )
    seeds = len(config["scales"]["smoke"]["closed_loop"]["seeds"])
    # the further objective's jobs plan the same model; the proprio-only control is lewm's
    # predictor, so its chain reruns too (but never a stand-in job)
    further = {
        "masking_episodes_objective": envs * seeds,
        "masking_merge_objective": envs,
        "mirage_probe_objective": envs,
        "planning_diagnosis_objective": diagnosed,
        "lewm_development_objective": envs,
    }
    control = {"train_proprio_only": envs}
    chain = {
        "score": len(SCORED),
        # its score audits; the planner's, per env; the closed-loop gap's
        "leakage_audit": len(SCORED) + envs + len(config["gap"]["envs"]),
        "masking_episodes": 2 * envs * seeds,  # lewm's and the control's
        "masking_merge": 2 * envs,
        "mirage_probe": 2 * envs,
        "planning_diagnosis": 2 * diagnosed,
        "lewm_development": 2 * envs,
        **further,
        **control,
        "gap_episodes": len(config["gap"]["envs"]) * len(config["gap"]["planners"]),
        **{
            name: 1
            for name in (
                "lewm_audits", "lewm_development_table", "masking", "replan_k",
                "mirage_enrichment", "planning_diagnosis_table", "leakage_audit_all",
                "paper_comparison", "summary", "figure", "closed_loop_gap",
                "channel_attribution",
            )
        },
    }  # fmt: skip
    cases = {
        "src/arcbench/models/lewm.py": {"train_lewm": len(SCORED), **chain},
        "src/arcbench/models/sigreg.py": {"train_lewm": len(SCORED), **chain},
    }
    for module, expected in cases.items():
        assert reruns_after_edit(smoke, module) == expected, module
