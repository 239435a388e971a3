"""The planning diagnosis: the variants it re-plans, the simulator oracle's costs, and that
its masking-budget model rows are the masking study's episodes re-run, and that a stopped
diagnosis resumes with the bytes of one that ran through."""

from __future__ import annotations

import io

import numpy as np
import pyarrow.parquet as pq
import pytest
import torch
from tiny import stop_after, tiny_model

from arcbench.envs.wall import WallEnv
from arcbench.formats.tables import ORACLE_OBJECTIVE as SIMULATOR
from arcbench.infra.resume import Resume
from arcbench.planning import diagnosis
from arcbench.planning.cem import CEMConfig
from arcbench.planning.diagnosis import run_diagnosis, variants
from arcbench.planning.episodes import SimulatorCost, run_episode
from arcbench.planning.study import StudySpec, episode_anchor

PARAMS = {"env": "wall", "seeds": [100], "episodes": 2, "sweep_ks": [1, 4], "confirm_ks": [1, 4],
          "steps": 20, "objective": "official_l2",
          "planner": {"iterations": 2, "samples": 6, "elites": 2, "horizon": 4}}  # fmt: skip
OFFICIAL = CEMConfig(iterations=3, samples=8, elites=3, horizon=4)


def test_variants_are_both_objectives_at_both_budgets() -> None:
    spec = StudySpec.from_params(PARAMS)
    got = [(v.objective, v.budget, v.k, v.planner) for v in variants(spec, OFFICIAL)]
    assert got == [
        (objective, budget, k, planner)
        for objective in ("official_l2", SIMULATOR)
        for budget, k, planner in (
            ("masking", 1, spec.planner), ("masking", 4, spec.planner), ("official", 4, OFFICIAL)
        )
    ]  # fmt: skip


def test_the_oracle_cost_is_the_true_cost_of_executing_each_sample() -> None:
    model, env = tiny_model(), WallEnv()
    anchor = env.sample_anchor(np.random.default_rng(0), "test")
    cost = SimulatorCost(model, env, anchor.goal)
    cost.observe(anchor.start)
    samples = torch.randn(3, 5, 10, generator=torch.Generator().manual_seed(1))  # [L, N, A]
    got = cost(samples)
    for n in range(5):
        executed = model.normalisation.env_actions(samples[:, n].numpy())  # Wall: no box
        final = env.rollout(anchor.start[None], executed[None])[:, -1]
        assert got[n].item() == pytest.approx(env.true_cost(final, anchor.goal[None])[0], rel=1e-6)


def test_the_masking_budget_model_rows_are_the_masking_episodes() -> None:
    model, env, spec = tiny_model(), WallEnv(), StudySpec.from_params(PARAMS)
    table = pq.read_table(
        io.BytesIO(run_diagnosis(model, env, spec, variants(spec, OFFICIAL), 2, 0, "tiny"))
    )
    rows = table.to_pylist()
    assert len(rows) == 6 * 2 and {r["seed"] for r in rows} == {100}
    for r in rows:
        if r["objective"] != "official_l2" or r["budget"] != "masking":
            continue
        anchor = episode_anchor(env, 0, 100, r["episode"], spec.steps)
        again = run_episode(
            model, env, anchor, r["k"], spec.planner, spec.steps, spec.objective, 100, r["episode"]
        )
        assert (again.success, again.final_cost) == (r["success"], r["final_cost"])
    official = [r for r in rows if r["budget"] == "official"]
    assert {r["planner_queries"] for r in official} == {OFFICIAL.iterations * OFFICIAL.samples}


def test_a_stopped_diagnosis_resumes_with_the_bytes_of_one_that_ran_through(
    tmp_path, monkeypatch
) -> None:
    """Stopped after 5 of its 12 episodes, then rerun with a fresh model and simulator: the 5
    kept outcomes are read back, not planned, and the table is byte-identical."""
    spec = StudySpec.from_params(PARAMS)
    through = run_diagnosis(tiny_model(), WallEnv(), spec, variants(spec, OFFICIAL), 2, 0, "tiny")
    resume = Resume(tmp_path / "job")
    with pytest.raises(KeyboardInterrupt):
        run_diagnosis(
            tiny_model(),
            WallEnv(),
            spec,
            variants(spec, OFFICIAL),
            2,
            0,
            "tiny",
            stop_after(5),
            resume,
        )
    assert resume.kept() == 5
    ran = []
    monkeypatch.setattr(diagnosis, "run_episode", lambda *a: ran.append(a) or run_episode(*a))
    again = run_diagnosis(
        tiny_model(), WallEnv(), spec, variants(spec, OFFICIAL), 2, 0, "tiny", resume=resume
    )
    assert len(ran) == 12 - 5
    assert again == through
