"""The released models' dims agree with this project's simulators, and DATA_STATS are tiled."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import REPO

from arcbench.envs.registry import env_module
from arcbench.infra.errors import ConfigError
from arcbench.models.official import (
    FRAMESKIP,
    OFFICIAL_DIMS,
    official_arch,
    official_data_stats,
    released_stats_mismatches,
    stats_comparison,
)

OFFICIAL = {
    "image_size": 224,
    "encoder": {"checkpoint": "dinov2_vits14", "patch_size": 14, "embed_dim": 384},
    "predictor": {"pred_dim": 384, "depth": 6},
    "envs": {
        "pusht": {
            "checkpoint": "jepa_wm_pusht",
            "data_stats": {
                "action_mean": [0.1, 0.2],
                "action_std": [1.0, 2.0],
                "proprio_mean": [0, 0, 0, 0],
                "proprio_std": [1, 1, 1, 1],
            },
        }
    },
}


@pytest.mark.parametrize("env", sorted(OFFICIAL_DIMS))
def test_official_dims_are_the_simulators(env: str) -> None:
    module = env_module(env)
    classes = [c for c in vars(module).values() if getattr(c, "__module__", "") == module.__name__]
    (cls,) = [c for c in classes if hasattr(c, "action_dim") and hasattr(c, "proprio_dim")]
    assert (cls.action_dim, cls.proprio_dim) == OFFICIAL_DIMS[env]
    assert cls.frameskip == FRAMESKIP


def test_arch_and_stats_are_in_model_action_units() -> None:
    arch = official_arch(OFFICIAL, "pusht")
    assert arch["predictor"]["action_dim"] == FRAMESKIP * 2
    assert arch["predictor"]["grid"] == [16, 16] and arch["predictor"]["enc_dim"] == 384
    assert "checkpoint" not in arch["encoder"]
    stats = official_data_stats(OFFICIAL, "pusht")
    assert stats["action_mean"] == [0.1, 0.2] * FRAMESKIP and stats["frameskip"] == FRAMESKIP


REFERENCE = json.loads((Path(__file__).parents[1] / "data/official-data-stats.json").read_text())
CONFIG = yaml.safe_load((REPO / "config.yaml").read_text())["official"]


def test_configured_statistics_are_the_released_ones() -> None:
    """config.yaml's data_stats equal the official DATA_STATS (tests/data holds the reference,
    copied from the release's app/plan_common/datasets/__init__.py at the commit it names)."""
    assert released_stats_mismatches(CONFIG, REFERENCE) == []
    for env, (action_dim, proprio_dim) in OFFICIAL_DIMS.items():
        tiled = official_data_stats(CONFIG, env)
        assert len(tiled["action_mean"]) == FRAMESKIP * action_dim
        assert len(tiled["proprio_std"]) == proprio_dim


def test_the_statistics_check_catches_a_changed_value_and_swapped_dims() -> None:
    changed = copy.deepcopy(CONFIG)
    changed["envs"]["pointmaze"]["data_stats"]["proprio_mean"][0] += 1e-6
    wall = changed["envs"]["wall"]["data_stats"]
    wall["proprio_std"] = wall["proprio_std"][::-1]
    found = released_stats_mismatches(changed, REFERENCE)
    assert [line.split(":")[0] for line in found] == ["pointmaze.proprio_mean", "wall.proprio_std"]
    del changed["envs"]["pusht"]["data_stats"]
    assert "pusht: no data_stats configured" in released_stats_mismatches(changed, REFERENCE)


def test_official_dims() -> None:
    assert OFFICIAL_DIMS == {
        "pusht": (2, 4),
        "metaworld": (4, 4),
        "pointmaze": (2, 4),
        "wall": (2, 2),
    }


def test_statistics_of_the_wrong_length_are_refused() -> None:
    wrong = {"envs": {"wall": {"data_stats": {**CONFIG["envs"]["wall"]["data_stats"]}}}}
    wrong["envs"]["wall"]["data_stats"]["proprio_mean"] = [32.0, 32.0, 0.0, 0.0]
    with pytest.raises(
        ConfigError,
        match=r"official\.envs\.wall\.data_stats\.proprio_mean: expected 2 values .* got 4",
    ):
        official_data_stats(wrong, "wall")


def test_stats_comparison_folds_model_actions_back_to_one_env_action() -> None:
    """A chunk of 5 env actions whose positions have means 0..4 and std 1 pools to mean 2 and
    std sqrt(1 + var(0..4)) = sqrt(3); proprio compares as it is."""
    ours = {
        "action_mean": [float(p) for p in range(5) for _ in range(2)],
        "action_std": [1.0] * 10,
        "proprio_mean": [30.0, 34.0],
        "proprio_std": [17.0, 34.0],
        "frameskip": 5,
    }
    rows = {(r["quantity"], r["dim"]): r for r in stats_comparison(ours, CONFIG, "wall")}
    assert rows[("action", 0)]["ours_mean"] == 2.0
    assert rows[("action", 1)]["ours_std"] == pytest.approx(np.sqrt(3.0))
    released = REFERENCE["envs"]["wall"]
    proprio = rows[("proprio", 1)]
    assert proprio["official_mean"] == released["proprio_mean"][1]
    assert proprio["std_ratio"] == pytest.approx(34.0 / released["proprio_std"][1])
    offset = (30.0 - released["proprio_mean"][0]) / released["proprio_std"][0]
    assert rows[("proprio", 0)]["mean_offset_in_official_std"] == pytest.approx(offset)
