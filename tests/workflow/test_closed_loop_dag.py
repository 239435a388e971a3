"""The closed loop in the smoke DAG: episodes, Table 6, Figure 5's table and figure, the
leakage audit of the planner's jobs, and exact replays of every stored episode."""

from __future__ import annotations

import json

import pandas as pd
import pytest
from conftest import Workflow

pytestmark = pytest.mark.smoke
CLOSED_ENVS = ("pointmaze", "pusht", "wall", "metaworld")
FAMILIES = ("local", "lewm")  # closed_loop.local_families: the stand-in and the end-to-end JEPA


def test_masking_tables_and_figure_are_built(smoke: Workflow) -> None:
    work = smoke.workdir
    masking = pd.read_csv(work / "results/tables/masking.csv")
    assert list(zip(masking["model"], masking["env"], strict=True)) == [
        (model, env) for model in FAMILIES for env in CLOSED_ENVS
    ]  # the stand-in's rows first, as before the end-to-end JEPA's were added
    ratio = dict(zip(masking["env"], masking["query_ratio"], strict=False))
    # six plans at k=1 for one at k=6 in 30 steps; MetaWorld's 100 steps: 20 plans for 4
    assert ratio == {"pointmaze": 6.0, "pusht": 6.0, "wall": 6.0, "metaworld": 5.0}
    labels = dict(zip(masking["env"], masking["label"], strict=False))
    assert labels["pusht"] == "paper domain" and labels["metaworld"] == "beyond the paper"
    assert (
        (masking["discordant_k1_only"] + masking["discordant_k6_only"]) <= masking["pairs"]
    ).all()
    replan = pd.read_csv(work / "results/tables/replan_k.csv")
    assert set(replan["group"]) == {"sweep", "confirmation"}
    figures = ("replan_k.pdf", "replan_k.png", "masking_example.pdf", "masking_example.png")
    for name in ("masking.tex", *(f"../figures/{f}" for f in figures)):
        assert (work / "results/tables" / name).stat().st_size > 0
    episodes = pd.read_parquet(work / "results/closed_loop/masking/pusht/local/episodes.parquet")
    assert set(episodes["k"]) == {1, 6} and episodes["seed"].nunique() == 2
    starts = episodes.groupby(["seed", "episode"])["start"].apply(
        lambda s: len({tuple(v) for v in s})
    )
    assert (starts == 1).all()  # paired: one start per episode, whatever k


def test_the_mirage_enrichment_is_built_and_labelled(smoke: Workflow) -> None:
    table = pd.read_csv(smoke.workdir / "results/tables/mirage_enrichment.csv")
    assert set(table["split"]) == {"median", "quartile"}
    labels = dict(zip(table["env"], table["label"], strict=False))
    beyond = {env: "beyond the paper" for env in CLOSED_ENVS if env != "pointmaze"}
    assert labels == {"pointmaze": "paper domain", **beyond}
    assert (table["high_n"] + table["low_n"] <= table["episodes"]).all()
    assert (table["ratio_ci_low"] > 0).all()  # zero cells still give a finite interval


def test_the_paper_comparison_holds_the_closed_loop_cells(smoke: Workflow) -> None:
    cells = pd.read_csv(smoke.workdir / "results/tables/paper_comparison.csv")
    closed = cells[cells["table"].isin(["masking", "replan_k", "mirage_enrichment"])]
    assert len(closed) == len(FAMILIES) * (18 + 4 + 5)  # each cell beside each family's value
    assert list(closed["our_model"].drop_duplicates()) == list(FAMILIES)
    sweep = closed[(closed["table"] == "replan_k") & (closed["row"] == "sweep k=1")]
    assert set(sweep["env"]) == {"pointmaze", "pusht"} and sweep["ours"].notna().all()


def test_metaworld_episodes_follow_the_official_route(smoke: Workflow) -> None:
    """100 env steps; the goal is the scripted expert's state after them from the same start."""
    work = smoke.workdir / "results/closed_loop/masking/metaworld/local"
    episodes = pd.read_parquet(work / "episodes.parquet")
    assert {sum(s) for s in episodes["plan_steps"]} == {100}
    plans = dict(zip(episodes["k"], episodes["plans"], strict=False))
    assert plans == {1: 20, 6: 4}  # L = min(6, chunks left): 6+6+6+2 chunks at k=6


def test_the_planning_diagnosis_replans_the_masking_episodes(smoke: Workflow) -> None:
    """The model rows at the masking budget are the masking study's own episodes, re-run; the
    oracle (simulator cost) and the official budget are rows beside them."""
    table = pd.read_csv(smoke.workdir / "results/tables/planning_diagnosis.csv")
    assert set(table["objective"]) == {"official_l2", "simulator"}
    assert set(zip(table["budget"], table["k"], strict=True)) == {
        ("masking", 1), ("masking", 6), ("official", 6)
    }  # fmt: skip
    assert set(table["model"]) == set(FAMILIES)
    for env, model in ((e, m) for e in ("pointmaze", "pusht") for m in FAMILIES):
        base = smoke.workdir / "results/closed_loop"
        rerun = pd.read_parquet(base / f"diagnosis/{env}/{model}/episodes.parquet")
        rerun = rerun[(rerun["objective"] == "official_l2") & (rerun["budget"] == "masking")]
        episodes = pd.read_parquet(base / f"masking/{env}/{model}/episodes.parquet")
        keys = ["seed", "episode", "k"]
        both = rerun.merge(episodes, on=keys, suffixes=("_rerun", ""))
        assert len(both) == len(rerun) > 0
        assert (both["final_cost_rerun"] == both["final_cost"]).all()
        assert (both["success_rerun"] == both["success"]).all()


def test_planner_jobs_pass_the_leakage_audit(smoke: Workflow) -> None:
    for env in CLOSED_ENVS:
        report = json.loads(
            (smoke.workdir / f"results/audits/leakage/masking/{env}.json").read_text()
        )
        # a job per episode seed and family
        assert report["ok"] and report["checked_jobs"] == 2 * len(FAMILIES)
        for job in report["jobs"]:
            assert job["job"].startswith("masking_episodes[") and job["roles_allowed"] == [
                "checkpoint",
                "model",
            ]
            assert {e["role"] for e in job["opened"]} == {"model"}
        probes = [f"results/closed_loop/masking/{env}/{m}/mirage_probe.parquet" for m in FAMILIES]
        assert sorted(report["diagnostic_tables"]) == sorted(probes)  # executed costs, by design


@pytest.mark.parametrize("model", FAMILIES)
@pytest.mark.parametrize("env", CLOSED_ENVS)
def test_every_stored_episode_replays_exactly(smoke: Workflow, env: str, model: str) -> None:
    config = str(smoke.repo / "config.yaml")
    proc = smoke.arcbench("replay", "--env", env, "--model", model, "--config", config)
    assert proc.returncode == 0, proc.stderr
    assert f"replayed 4 episode(s) of {env}/{model}: 0 differ" in proc.stdout
