"""A stopped training loop resumes from its kept state and ends with the very weights of an
uninterrupted run: the encoder's pre-training (both objectives) and the predictor's training."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import torch

from arcbench.infra.resume import Resume
from arcbench.models.local import state_parts, train_local_encoder, train_local_predictor
from arcbench.models.training_state import UNIT

ARCH = {"img_size": 16, "patch_size": 8, "embed_dim": 16, "depth": 1, "num_heads": 2}
PREDICTOR = {"pred_dim": 16, "proprio_emb_dim": 4, "depth": 1, "num_heads": 2, "mlp_ratio": 2.0}
STATS = {"action_mean": [0.0] * 10, "action_std": [1.0] * 10, "proprio_mean": [0.0] * 4,
         "proprio_std": [1.0] * 4, "frameskip": 5}  # fmt: skip


def _data() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    return {
        "images": rng.integers(0, 255, size=(2, 8, 16, 16, 3), dtype=np.uint8),
        "actions": rng.normal(size=(2, 35, 2)),
        "proprio": rng.normal(size=(2, 8, 4)).astype(np.float32),
    }


def _encoder_settings(objective: str) -> dict:
    return {"arch": ARCH, "objective": objective, "steps": 40, "batch": 2, "lr": 1e-3,
            "seed": 1, "device": "cpu"}  # fmt: skip


def _predictor_settings() -> dict:
    return {"encoder_arch": ARCH, "arch": PREDICTOR, "epochs": 3, "batch": 4, "lr": 1e-3,
            "hist": 2, "rollout_steps": 2, "seed": 0, "device": "cpu"}  # fmt: skip


def _stop_after(steps: int, seen: list[int]) -> Callable[[int], None]:
    """A progress callback that records each advance and raises KeyboardInterrupt (a kill, seen
    from inside) once `steps` optimiser steps have been counted."""

    def progress(n: int) -> None:
        seen.append(n)
        if sum(seen) == steps:
            raise KeyboardInterrupt

    return progress


def _equal(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.parametrize("objective", ["image", "video"])
def test_a_stopped_encoder_pre_training_resumes_to_the_same_weights(
    objective: str, tmp_path: Path
) -> None:
    images, settings = _data()["images"], _encoder_settings(objective)
    whole = state_parts(train_local_encoder(images, settings))
    resume, first = Resume(tmp_path / "job"), []
    with pytest.raises(KeyboardInterrupt):
        train_local_encoder(images, settings, _stop_after(13, first), resume)
    assert resume.kept() == 1  # kept every 40 // 20 = 2 steps: the last at step 12
    second: list[int] = []
    resumed = state_parts(train_local_encoder(images, settings, second.append, resume))
    assert second[0] == 12 and len(second) == 1 + 40 - 12  # the bar starts at 12, 28 steps run
    assert _equal(whole, resumed)


def test_a_stopped_predictor_training_resumes_at_its_last_epoch_to_the_same_weights(
    tmp_path: Path,
) -> None:
    data, settings = _data(), _predictor_settings()
    encoder = state_parts(train_local_encoder(data["images"], _encoder_settings("none")))
    whole = train_local_predictor(data, STATS, encoder, settings)
    resume, first = Resume(tmp_path / "job"), []
    with pytest.raises(KeyboardInterrupt):  # 10 windows // batch 4: 2 steps an epoch
        train_local_predictor(data, STATS, encoder, settings, _stop_after(3, first), resume)
    second: list[int] = []
    resumed = train_local_predictor(data, STATS, encoder, settings, second.append, resume)
    assert second == [2, 1, 1, 1, 1]  # epoch 1 was kept; epochs 2 and 3 run (again)
    assert _equal(whole["predictor"], resumed["predictor"])
    assert _equal(whole["proprio_encoder"], resumed["proprio_encoder"])


def test_an_unreadable_kept_state_trains_from_the_start(tmp_path: Path) -> None:
    images, settings = _data()["images"], _encoder_settings("image")
    resume = Resume(tmp_path / "job")
    resume.folder.mkdir(parents=True)
    (resume.folder / f"{UNIT}.npz").write_bytes(b"not a zip")
    seen: list[int] = []
    resumed = state_parts(train_local_encoder(images, settings, seen.append, resume))
    assert seen == [1] * 40
    assert _equal(state_parts(train_local_encoder(images, settings)), resumed)
