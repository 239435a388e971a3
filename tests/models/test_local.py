"""The local stand-ins as the DAG builds them: deterministic, in the released layout, trained in
the units the world model scores in."""

from __future__ import annotations

import numpy as np
import torch

from arcbench.models.local import (
    encoder_steps,
    predictor_steps,
    state_parts,
    train_local_encoder,
    train_local_predictor,
)

ARCH = {"img_size": 16, "patch_size": 8, "embed_dim": 16, "depth": 1, "num_heads": 2}
PREDICTOR = {"pred_dim": 16, "proprio_emb_dim": 4, "depth": 1, "num_heads": 2, "mlp_ratio": 2.0}


def _data(frames: int = 6) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    return {
        "images": rng.integers(0, 255, size=(2, frames, 16, 16, 3), dtype=np.uint8),
        "actions": rng.normal(size=(2, (frames - 1) * 5, 2)),
        "proprio": rng.normal(size=(2, frames, 4)).astype(np.float32),
    }


def _stats() -> dict:
    return {
        "action_mean": [0.0] * 10,
        "action_std": [1.0] * 10,
        "proprio_mean": [0.0] * 4,
        "proprio_std": [1.0] * 4,
        "frameskip": 5,
    }


def _settings(epochs: int = 1) -> dict:
    return {
        "encoder_arch": ARCH,
        "arch": PREDICTOR,
        "epochs": epochs,
        "batch": 4,
        "lr": 1e-3,
        "hist": 2,
        "rollout_steps": 2,
        "seed": 0,
        "device": "cpu",
    }


def _equal(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


def test_random_encoder_has_no_steps_and_is_seeded() -> None:
    settings = {"arch": ARCH, "objective": "none", "steps": 5, "batch": 2, "lr": 1e-3}
    settings |= {"seed": 3, "device": "cpu"}
    assert encoder_steps(settings) == 0
    images = _data()["images"]
    one, two = (state_parts(train_local_encoder(images, settings)) for _ in range(2))
    assert _equal(one, two)


def test_predictor_checkpoint_is_deterministic_and_in_the_released_layout() -> None:
    encoder = state_parts(
        train_local_encoder(
            _data()["images"],
            {"arch": ARCH, "objective": "none", "steps": 0, "batch": 2, "lr": 0.0, "seed": 0}
            | {"device": "cpu"},
        )
    )
    data, steps = _data(), []
    parts = train_local_predictor(data, _stats(), encoder, _settings(2), steps.append)
    assert len(steps) == predictor_steps(data, _settings(2)) == 2  # 6 windows // batch 4, x2
    assert {"predictor", "proprio_encoder", "opt", "scaler", "epoch", "arch", "stats"} == set(parts)
    assert parts["arch"]["predictor"]["action_dim"] == 10 and parts["stats"] == _stats()
    again = train_local_predictor(data, _stats(), encoder, _settings(2))
    assert _equal(parts["predictor"], again["predictor"])
    shifted = {**_stats(), "action_mean": [1.0] * 10}  # other units: another predictor
    other = train_local_predictor(data, shifted, encoder, _settings(2))
    assert not _equal(parts["predictor"], other["predictor"])
