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
    assert set(table["objective"]) == {"official_l2", "simulator"}
    assert set(table["k"]) == {1} and set(table["budget"]) == {"masking"}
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
    chain = {
        "score": len(SCORED),
        # its score audits; the planner's, per env; the closed-loop gap's
        "leakage_audit": len(SCORED) + envs + len(config["gap"]["envs"]),
        "masking_episodes": envs * seeds,
        "masking_merge": envs,
        "mirage_probe": envs,
        "planning_diagnosis": diagnosed,
        "lewm_development": envs,
        "gap_episodes": len(config["gap"]["envs"]) * len(config["gap"]["planners"]),
        **{
            name: 1
            for name in (
                "lewm_audits", "lewm_development_table", "masking", "replan_k",
                "mirage_enrichment", "planning_diagnosis_table", "leakage_audit_all",
                "paper_comparison", "summary", "figure", "closed_loop_gap",
            )
        },
    }  # fmt: skip
    cases = {
        "src/arcbench/models/lewm.py": {"train_lewm": len(SCORED), **chain},
        "src/arcbench/models/sigreg.py": {"train_lewm": len(SCORED), **chain},
    }
    for module, expected in cases.items():
        assert reruns_after_edit(smoke, module) == expected, module
