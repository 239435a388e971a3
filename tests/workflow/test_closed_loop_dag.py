"""The closed loop in the smoke DAG: episodes, Table 6, Figure 5's table and figure, the
leakage audit of the planner's jobs, and exact replays of every stored episode."""

from __future__ import annotations

import json

import pandas as pd
import pytest
from conftest import SMOKE_TARGETS, Workflow, scheduled_jobs

from arcbench.infra.config import load_yaml

pytestmark = pytest.mark.smoke
CLOSED_ENVS = ("pointmaze", "pusht", "wall", "metaworld")
FAMILIES = ("local", "lewm")  # the model families of closed_loop.local_families
PLANNED = ("local", "lewm", "proprio_only")  # ... with the proprio-only control
# every closed-loop run in table order: (model, objective, kind); lewm plans every objective of
# closed_loop.objective, the control its own, the floors none
RUNS = (
    ("local", "official_l2", "model"),
    ("lewm", "official_l2", "model"),
    ("lewm", "visual_l2", "model"),
    ("proprio_only", "proprio_l2", "control"),
    ("zero_action", "none", "floor"),
    ("random_action", "none", "floor"),
)


def test_masking_tables_and_figure_are_built(smoke: Workflow) -> None:
    work = smoke.workdir
    masking = pd.read_csv(work / "results/tables/masking.csv")
    columns = ["model", "objective", "kind", "env"]
    assert list(masking[columns].itertuples(index=False, name=None)) == [
        (*run, env) for run in RUNS for env in CLOSED_ENVS
    ]  # the stand-in's rows first, as before the end-to-end JEPA's were added
    floors = masking[masking["kind"] == "floor"]
    assert (floors["k1_success"] == floors["k6_success"]).all() and (floors["delta_pp"] == 0).all()
    masking = masking[masking["model"] == "local"]
    ratio = dict(zip(masking["env"], masking["query_ratio"], strict=False))
    # six plans at k=1 for one at k=6 in 30 steps; MetaWorld's 100 steps: 20 plans for 4
    assert ratio == {"pointmaze": 6.0, "pusht": 6.0, "wall": 6.0, "metaworld": 5.0}
    labels = dict(zip(masking["env"], masking["label"], strict=False))
    assert labels["pusht"] == "paper domain" and labels["metaworld"] == "beyond the paper"
    assert (
        (masking["discordant_k1_only"] + masking["discordant_k6_only"]) <= masking["pairs"]
    ).all()
    replan = pd.read_csv(work / "results/tables/replan_k.csv")
    assert set(replan["group"]) == {"sweep", "confirmation", "floor"}
    assert set(replan[replan["group"] == "floor"]["kind"]) == {"floor"}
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
    assert set(table["split"]) == {"median", "quartile", "top1_wrong"}
    primary = table[table["role"] == "primary"]
    assert set(zip(primary["split"], primary["population"], strict=True)) == {
        ("median", "pooled"), ("quartile", "pooled")
    }  # fmt: skip
    runs = set(zip(table["model"], table["objective"], table["kind"], strict=True))
    assert runs == {run for run in RUNS if run[2] != "floor"}  # a floor has no first plan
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
    planned = table[table["kind"] != "floor"]
    assert set(zip(planned["model"], planned["objective"], strict=True)) == {
        ("local", "official_l2"), ("local", "simulator"), ("lewm", "official_l2"),
        ("lewm", "simulator"), ("lewm", "visual_l2"), ("proprio_only", "proprio_l2"),
    }  # fmt: skip
    assert set(zip(planned["budget"], planned["k"], strict=True)) == {
        ("masking", 1), ("masking", 6), ("official", 6)
    }  # fmt: skip
    floors = table[table["kind"] == "floor"]
    assert set(floors["objective"]) == {"zero_action", "random_action"}
    assert set(floors["episodes"]) == set(planned["episodes"])  # the diagnosed episodes only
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
        # a job per episode seed and planned run (each family, each objective of lewm)
        planned = [run for run in RUNS if run[2] != "floor"]
        assert report["ok"] and report["checked_jobs"] == 2 * len(planned)
        for job in report["jobs"]:
            assert job["job"].split("[")[0] in {"masking_episodes", "masking_episodes_objective"}
            assert job["roles_allowed"] == ["checkpoint", "model"]
            assert {e["role"] for e in job["opened"]} == {"model"}
        folders = [f"{m}" for m in PLANNED] + ["lewm/visual_l2"]
        probes = [
            f"results/closed_loop/masking/{env}/{folder}/{name}.parquet"
            for folder in folders
            for name in ("mirage_probe", "mirage_probe_official")
        ]
        assert sorted(report["diagnostic_tables"]) == sorted(probes)  # executed costs, by design


@pytest.mark.parametrize("model", PLANNED)
@pytest.mark.parametrize("env", CLOSED_ENVS)
def test_every_stored_episode_replays_exactly(smoke: Workflow, env: str, model: str) -> None:
    config = str(smoke.repo / "config.yaml")
    proc = smoke.arcbench("replay", "--env", env, "--model", model, "--config", config)
    assert proc.returncode == 0, proc.stderr
    assert f"replayed 4 episode(s) of {env}/{model}: 0 differ" in proc.stdout


def test_every_closed_loop_product_has_both_objectives_the_control_and_the_floors(
    smoke: Workflow,
) -> None:
    """lewm x {official_l2, visual_l2}, the proprio-only control and the floors reach every
    closed-loop table, and the attribution table compares every pair of an env's runs."""
    work = smoke.workdir / "results/tables"
    for table in ("masking", "replan_k"):
        rows = pd.read_csv(work / f"{table}.csv")
        found = set(zip(rows["model"], rows["objective"], rows["kind"], strict=True))
        assert found == set(RUNS), table
    attribution = pd.read_csv(work / "channel_attribution.csv")
    for env in CLOSED_ENVS:
        pairs = attribution[attribution["env"] == env]
        assert len(pairs) == len(RUNS) * (len(RUNS) - 1) // 2
        assert "lewm (visual l2)" in set(pairs["a"]) | set(pairs["b"])
        assert "control: proprio_only (proprio l2)" in set(pairs["a"]) | set(pairs["b"])
        assert (pairs["a_only"] + pairs["b_only"] <= pairs["episodes"]).all()
    assert (work / "channel_attribution.tex").stat().st_size > 0
    further = smoke.workdir / "results/closed_loop/masking/pusht/lewm/visual_l2/episodes.parquet"
    primary = smoke.workdir / "results/closed_loop/masking/pusht/lewm/episodes.parquet"
    a, b = pd.read_parquet(further), pd.read_parquet(primary)
    assert list(a["start"].map(tuple)) == list(b["start"].map(tuple))  # the same episodes


def test_adding_an_objective_reruns_only_its_jobs_and_the_tables(smoke: Workflow) -> None:
    """A further objective of closed_loop.objective is a run of its own: no existing episode,
    probe, diagnosis, development or training job reruns, only its jobs and the tables."""
    config = load_yaml(smoke.repo / "config.yaml")
    envs, seeds = len(CLOSED_ENVS), len(config["scales"]["smoke"]["closed_loop"]["seeds"])
    diagnosed = len(config["closed_loop"]["diagnosis_envs"])
    tables = {  # the tables that read the closed loop's runs, and what is drawn from them
        "masking", "replan_k", "mirage_enrichment", "planning_diagnosis_table",
        "lewm_development_table", "channel_attribution", "paper_comparison", "summary", "figure",
    }  # fmt: skip
    added = "closed_loop={'objective': ['official_l2', 'visual_l2', 'l1']}"
    jobs = scheduled_jobs(smoke.snakemake("-n", *SMOKE_TARGETS, "--config", added).stdout)
    assert {"masking", "planning_diagnosis_table", "channel_attribution"} <= set(jobs)
    assert {k: v for k, v in jobs.items() if k not in tables} == {
        "masking_episodes_objective": envs * seeds,
        "masking_merge_objective": envs,
        "mirage_probe_objective": envs,
        "planning_diagnosis_objective": diagnosed,
        "lewm_development_objective": envs,
        "leakage_audit": envs,  # the planner's audit of each env reads the new traced jobs
        "leakage_audit_all": 1,
    }


@pytest.mark.parametrize(
    ("args", "what"),
    [
        (("--model", "lewm", "--objective", "visual_l2"), "lewm"),
        (("--model", "random_action", "--study", "floor"), "random_action"),
    ],
)
def test_further_objectives_and_floors_replay_exactly(
    smoke: Workflow, args: tuple[str, ...], what: str
) -> None:
    config = str(smoke.repo / "config.yaml")
    proc = smoke.arcbench("replay", "--env", "pusht", *args, "--config", config)
    assert proc.returncode == 0, proc.stderr
    assert f"of pusht/{what}: 0 differ" in proc.stdout
