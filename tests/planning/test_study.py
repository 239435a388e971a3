"""The closed-loop study's design: paired runs, the sweep on the first seed, disjoint seeds; a
stopped study resumes with the bytes of one that ran through."""

from __future__ import annotations

import pytest
from tiny import stop_after, tiny_model

from arcbench.envs.wall import WallEnv
from arcbench.infra.resume import Resume
from arcbench.planning import study
from arcbench.planning.cem import PlanningError
from arcbench.planning.episodes import run_episode
from arcbench.planning.study import StudySpec, check_disjoint, episode_tables, run_study

PARAMS = {"env": "pusht", "seeds": [100, 101], "episodes": 2, "sweep_ks": [1, 2, 6],
          "confirm_ks": [1, 6], "steps": 30, "objective": "official_l2",
          "planner": {"iterations": 2, "samples": 8, "elites": 2, "horizon": 6}}  # fmt: skip


def test_runs_pair_every_k_on_each_episode_and_sweep_the_first_seed() -> None:
    runs = StudySpec.from_params(PARAMS).runs()
    assert runs[:3] == [(100, 0, 1), (100, 0, 2), (100, 0, 6)]
    assert [r for r in runs if r[0] == 101] == [(101, 0, 1), (101, 0, 6), (101, 1, 1), (101, 1, 6)]
    assert len(runs) == len(set(runs))  # no episode runs twice


def test_episode_seeds_must_be_disjoint_from_the_pools() -> None:
    spec = StudySpec.from_params(PARAMS)
    check_disjoint(spec.env, spec.seeds, {"test": [0, 1]})
    with pytest.raises(PlanningError, match="overlap the 'test' pool's seeds \\[0, 101\\]"):
        check_disjoint(spec.env, spec.seeds, {"test": [0, 101]})


def test_a_stopped_study_resumes_with_the_bytes_of_one_that_ran_through(tmp_path, monkeypatch):
    """Stopped after 3 of 5 episodes, then rerun in a new process's worth of objects (a fresh
    model and simulator): the 3 kept episodes are read back, not run, and both tables are
    byte-identical to an uninterrupted run's."""
    params = {**PARAMS, "env": "wall", "seeds": [100, 101], "episodes": 1}
    spec = StudySpec.from_params(params)
    through = episode_tables("wall", "tiny", run_study(tiny_model(), WallEnv(), spec, 0))
    resume = Resume(tmp_path / "job")
    with pytest.raises(KeyboardInterrupt):
        run_study(tiny_model(), WallEnv(), spec, 0, stop_after(3), resume)
    assert resume.kept() == 3
    ran = []
    monkeypatch.setattr(study, "run_episode", lambda *a: ran.append(a) or run_episode(*a))
    resumed = run_study(tiny_model(), WallEnv(), spec, 0, resume=resume)
    assert len(ran) == len(spec.runs()) - 3 == 2
    assert episode_tables("wall", "tiny", resumed) == through
