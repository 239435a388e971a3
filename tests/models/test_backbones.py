"""The encoder swap's backbones per model source: names, models, labels, the paper rows each
row is compared with, and the architecture of an official swap model."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from arcbench.infra.errors import ConfigError
from arcbench.models.backbones import official_order, swap_arch, swap_backbones

CONFIG = yaml.safe_load((Path(__file__).parents[2] / "config.yaml").read_text())


def test_local_backbones_are_the_stand_ins_and_vjepa_stands_for_all_three_rows() -> None:
    swap = swap_backbones(CONFIG)
    assert {n: b["model"] for n, b in swap.items()} == {
        "dinov2": "local", "vjepa": "local_vjepa", "random": "local_random"
    }  # fmt: skip
    assert swap["vjepa"]["key"] == "vjepa1_vitl16|vjepa2_vitl16|vjepa2_vitg16"
    assert swap["dinov2"]["key"] == "dinov2" and swap["random"]["key"] == ""


def test_official_backbones_are_the_released_encoders_in_the_papers_order() -> None:
    config = {**CONFIG, "models": "official"}
    swap = swap_backbones(config)
    assert list(swap) == ["dinov2_vits14", "vjepa1_vitl16", "vjepa2_vitl16", "vjepa2_vitg16"]
    assert [b["key"] for b in swap.values()] == ["dinov2", *list(swap)[1:]]
    assert all(b["model"] == f"official_{n}" for n, b in swap.items())
    assert official_order(["vjepa2_vitg16", "mine", "dinov2_vits14"]) == [
        "dinov2_vits14", "vjepa2_vitg16", "mine"
    ]  # fmt: skip


def test_a_backbone_without_a_checkpoint_or_an_unknown_example_is_a_named_error() -> None:
    config = copy.deepcopy(CONFIG)
    config["official"]["swap"]["backbones"]["mine"] = {"family": "vjepa"}
    with pytest.raises(ConfigError, match=r"official.swap.backbones.mine has no checkpoints.mine"):
        swap_backbones(config)
    config = copy.deepcopy(CONFIG)
    config["examples"]["backbone"]["official"] = "vjepa3"
    with pytest.raises(ConfigError, match=r"examples.backbone.official is 'vjepa3'"):
        swap_backbones(config)


def test_the_swap_predictor_is_dino_wm_at_the_encoders_width_and_token_grid() -> None:
    vitg = swap_arch(CONFIG, "vjepa2_vitg16", "metaworld")
    assert vitg["predictor"]["family"] == "dino_wm"
    assert vitg["predictor"]["enc_dim"] == 1408 and vitg["predictor"]["grid"] == [16, 16]
    assert vitg["predictor"]["action_dim"] == 20 and vitg["predictor"]["proprio_dim"] == 4
    assert vitg["image_size"] == 224  # rendered at 224, resized to 256 by the encoder
    dino = swap_arch(CONFIG, "dinov2_vits14", "pusht")
    assert dino["predictor"]["enc_dim"] == 384 and dino["predictor"]["grid"] == [16, 16]
    assert dino["encoder"]["family"] == "dinov2" and dino["predictor"]["action_dim"] == 10
