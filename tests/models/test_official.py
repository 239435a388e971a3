"""The released models' dims agree with this project's simulators, and DATA_STATS are tiled."""

from __future__ import annotations

import pytest

from arcbench.envs.registry import env_module
from arcbench.models.official import FRAMESKIP, OFFICIAL_DIMS, official_arch, official_data_stats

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
