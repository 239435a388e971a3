"""Pools: deterministic bytes, seeds that matter, the configured families, disjoint splits."""

from __future__ import annotations

import copy
import io
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from arcbench.formats import tables
from arcbench.infra.config import load_yaml
from arcbench.infra.errors import ConfigError
from arcbench.pools.candidates import PoolSpec, env_settings, make_pool, spec_from_config

REPO = Path(__file__).resolve().parents[2]
CONFIG = load_yaml(REPO / "config.yaml")
ENVS = ["wall", "pointmaze", "umaze", "fourrooms", "pusht", "metaworld"]


def _spec(env: str, split: str = "test", seeds=(0,), anchors: int = 2) -> PoolSpec:
    config = copy.deepcopy(CONFIG)
    config["scale"] = "smoke"
    spec = spec_from_config(config, env, split)
    return PoolSpec(env, split, tuple(seeds), anchors, spec.families, spec.horizon)


@pytest.mark.parametrize("env", ENVS)
def test_same_seed_gives_identical_bytes_and_a_new_seed_changes_them(env: str) -> None:
    spec = _spec(env)
    first = make_pool(spec, 0, env_settings(CONFIG))
    assert first == make_pool(spec, 0, env_settings(CONFIG))
    assert first[0] != make_pool(spec, 1, env_settings(CONFIG))[0]  # the root seed
    other = _spec(env, seeds=(5,))
    assert first[0] != make_pool(other, 0, env_settings(CONFIG))[0]  # the pool seed


@pytest.mark.parametrize("env", ENVS)
def test_pool_has_the_configured_families_and_shapes(env: str) -> None:
    spec = _spec(env, anchors=2)
    anchors_bytes, cands_bytes = make_pool(spec, 0, env_settings(CONFIG))
    anchors = pq.read_table(io.BytesIO(anchors_bytes))
    cands = pq.read_table(io.BytesIO(cands_bytes))
    assert anchors.num_rows == 2 and anchors.column("split").to_pylist() == ["test", "test"]
    assert cands.num_rows == 2 * spec.n_candidates
    families = cands.column("family").to_pylist()[: spec.n_candidates]
    assert sorted(families) == sorted(name for name, count in spec.families for _ in range(count))
    horizon = int(cands.schema.metadata[b"horizon"])
    actions = tables.list_column(cands, "actions")
    assert horizon == spec.horizon and actions.shape[1] % horizon == 0
    assert np.isfinite(actions).all()
    assert cands.column("cand_id").to_pylist()[: spec.n_candidates] == list(
        range(spec.n_candidates)
    )


def test_splits_must_use_disjoint_seeds() -> None:
    config = copy.deepcopy(CONFIG)
    config["scale"] = "smoke"
    config["scales"]["smoke"]["pools"]["wall"]["val"]["seeds"] = [0]
    with pytest.raises(ConfigError, match=r"splits 'test' and 'val' share pool seeds \[0\]"):
        spec_from_config(config, "wall", "test")


def test_unconfigured_pool_is_named() -> None:
    config = copy.deepcopy(CONFIG)
    config["scale"] = "smoke"
    with pytest.raises(ConfigError, match=r"scales.smoke.pools.pusht.train"):
        spec_from_config(config, "pusht", "train")


@pytest.mark.parametrize("env", ["pusht", "metaworld", "umaze", "fourrooms"])
def test_candidate_ids_carry_no_family(env: str) -> None:
    """Ids are a per-anchor permutation from the anchor's own stream: the first family (the
    expert or goal-segment replay, often the best candidate) is not always cand_id 0, and a
    lowest-id tie-break could no longer favour it."""
    spec = _spec(env, anchors=12)
    _, cands_bytes = make_pool(spec, 0, env_settings(CONFIG))
    cands = pq.read_table(io.BytesIO(cands_bytes)).to_pandas()
    first_family = spec.families[0][0]
    positions = []
    for _, group in cands.groupby("anchor_id"):
        assert sorted(group["cand_id"]) == list(range(len(group)))  # a permutation
        positions += group.loc[group["family"] == first_family, "cand_id"].tolist()
    assert len(set(positions)) > len(positions) // 3, positions  # spread, not pinned at 0
