"""A study run one seed per job and merged is byte for byte the study run in one job; shards
that overlap or belong to another model are refused, naming the file."""

from __future__ import annotations

import io

import numpy as np
import pyarrow.parquet as pq
import pytest
from tiny import tiny_model

from arcbench.envs.wall import WallEnv
from arcbench.planning.cem import PlanningError
from arcbench.planning.shards import ShardError, merge
from arcbench.planning.study import StudySpec, episode_tables, run_study

PARAMS = {"env": "wall", "seeds": [100, 101], "episodes": 1, "sweep_ks": [1, 2, 6],
          "confirm_ks": [1, 6], "steps": 30, "objective": "official_l2",
          "planner": {"iterations": 2, "samples": 8, "elites": 2, "horizon": 6}}  # fmt: skip


def _shard(spec: StudySpec, seed: int, model: str = "tiny"):
    table, trajectories = episode_tables(
        "wall", model, run_study(tiny_model(), WallEnv(), spec.for_seed(seed), 0)
    )
    with np.load(io.BytesIO(trajectories)) as data:
        return (f"seed{seed}.parquet", pq.read_table(io.BytesIO(table))), dict(data)


@pytest.fixture(scope="module")
def shards():
    spec = StudySpec.from_params(PARAMS)
    return spec, [_shard(spec, seed) for seed in reversed(spec.seeds)]  # any order


def test_per_seed_jobs_merge_to_the_bytes_of_one_study_job(shards) -> None:
    spec, parts = shards
    assert [r for p in (spec.for_seed(s) for s in spec.seeds) for r in p.runs()] == spec.runs()
    whole = episode_tables("wall", "tiny", run_study(tiny_model(), WallEnv(), spec, 0))
    assert merge("tiny", [t for t, _ in parts], [a for _, a in parts]) == whole


def test_a_seed_outside_the_study_is_refused() -> None:
    with pytest.raises(PlanningError, match=r"seed 7 is not one of the study's \(100, 101\)"):
        StudySpec.from_params(PARAMS).for_seed(7)


def test_overlapping_shards_and_another_models_shard_are_refused(shards) -> None:
    spec, parts = shards
    tables, arrays = [t for t, _ in parts], [a for _, a in parts]
    with pytest.raises(ShardError, match=r"seed100\.parquet: episode \(seed, episode, k\) "):
        merge("tiny", tables + tables[1:], arrays + arrays[1:])
    other = _shard(spec, 101, model="other")[0]
    with pytest.raises(ShardError, match=r"seed101\.parquet: episodes of model 'other'"):
        merge("tiny", [other], arrays[:1])
