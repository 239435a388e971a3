"""The closed-loop study's design: paired runs, the sweep on the first seed, disjoint seeds."""

from __future__ import annotations

import pytest

from arcbench.planning.cem import PlanningError
from arcbench.planning.study import StudySpec, check_disjoint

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
