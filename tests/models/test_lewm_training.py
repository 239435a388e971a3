"""Training the end-to-end JEPA: deterministic to the byte, resumable, and kept from collapse
by SIGReg alone (the same loop without it collapses)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import torch

from arcbench.infra.resume import Resume
from arcbench.models.checkpoint import save_bytes
from arcbench.models.lewm_training import LeWMSettings, train_lewm, window_frames

ARCH = {"channels": [4, 8], "hidden": 16, "latent": 8, "pred_hidden": 16, "pred_depth": 2}
STATS = {
    "action_mean": [0.0] * 10,
    "action_std": [1.0] * 10,
    "proprio_mean": [0.0] * 2,
    "proprio_std": [1.0] * 2,
    "frameskip": 5,
}


def _data() -> dict[str, np.ndarray]:
    """Frames that show a moving square, so there is something to predict."""
    rng = np.random.default_rng(0)
    n, frames = 12, 6
    pos = rng.integers(0, 12, size=(n, 1, 2)) + np.arange(frames)[None, :, None] % 4
    images = np.zeros((n, frames, 16, 16, 3), dtype=np.uint8)
    for i in range(n):
        for f in range(frames):
            y, x = pos[i, f]
            images[i, f, y : y + 4, x : x + 4] = 255
    return {
        "images": images,
        "actions": rng.normal(size=(n, (frames - 1) * 5, 2)),
        "proprio": pos.astype(np.float64),
    }


def _settings(**changes: object) -> LeWMSettings:
    base = dict(
        arch=ARCH, steps=20, batch=8, lr=3e-3, rollout_steps=2, sigreg_weight=0.09,
        projections=32, knots=17, val_fraction=0.2, seed=0,
    )  # fmt: skip
    return LeWMSettings(**{**base, **changes})


def test_same_seed_same_bytes_and_report() -> None:
    first, second = (train_lewm(_data(), STATS, _settings()) for _ in range(2))
    assert save_bytes(first[0]) == save_bytes(second[0])
    assert save_bytes(first[1]) == save_bytes(second[1])
    assert first[2] == second[2]
    assert first[2]["val_trajectories"] == 2  # the last 20% are held out
    other = train_lewm(_data(), STATS, _settings(seed=1))
    assert save_bytes(other[0]) != save_bytes(first[0])


def stop_after(units: int) -> Callable[[int], None]:
    """A progress callback that raises KeyboardInterrupt (a kill, seen from inside) once
    `units` steps have finished."""
    finished: list[int] = []

    def progress(n: int) -> None:
        finished.append(n)
        if len(finished) == units:
            raise KeyboardInterrupt

    return progress


def test_a_stopped_run_resumes_to_the_same_weights(tmp_path: Path) -> None:
    whole = train_lewm(_data(), STATS, _settings())
    resume = Resume(tmp_path / "resume")
    with pytest.raises(KeyboardInterrupt):  # stopped after 13 of 20 steps (kept every 2)
        train_lewm(_data(), STATS, _settings(), stop_after(13), resume)
    assert resume.kept() == 1
    again = train_lewm(_data(), STATS, _settings(), None, resume)
    assert save_bytes(again[0]) == save_bytes(whole[0])
    assert save_bytes(again[1]) == save_bytes(whole[1])


def _spread(parts: dict) -> float:
    """The latents' variance over the dataset's frames for a trained encoder file."""
    from arcbench.models.lewm import Encoder, LeWMConfig, Projector, normalise_frames

    config = LeWMConfig(image_size=16, action_dim=10, proprio_dim=2, **ARCH)
    encoder, projector = Encoder(config).eval(), Projector(config).eval()
    encoder.load_state_dict(parts["encoder"])
    projector.load_state_dict(parts["projector"])
    frames = torch.from_numpy(_data()["images"].reshape(-1, 16, 16, 3))
    with torch.no_grad():
        return float(projector(encoder(normalise_frames(frames))).var(0).mean())


def test_sigreg_prevents_the_collapse_the_prediction_loss_alone_finds() -> None:
    steps = {"steps": 60, "lr": 1e-2}
    with_reg = train_lewm(_data(), STATS, _settings(**steps))
    without = train_lewm(_data(), STATS, _settings(**steps, sigreg_weight=0.0))
    assert _spread(with_reg[0]) > 0.2
    assert _spread(without[0]) < 0.1 * _spread(with_reg[0])


def test_history_windows_pad_the_trajectory_start_and_the_drawn_missing_past() -> None:
    frames, valid = window_frames(np.array([0, 1, 4]), 2, 1, keep=np.array([2, 2, 1]))
    assert frames.tolist() == [[0, 0, 0, 1], [0, 0, 1, 2], [2, 3, 4, 5]]
    # start 0 has no past, start 1 one frame before it, start 4 keeps only its newest slot
    assert valid.tolist() == [[False, False], [False, True], [False, True]]
    no_history, flags = window_frames(np.array([3]), 0, 2)
    assert no_history.tolist() == [[3, 4, 5]] and flags is None


def test_history_training_is_deterministic_and_reads_its_past() -> None:
    settings = _settings(arch={**ARCH, "history": 3})
    first, second = (train_lewm(_data(), STATS, settings) for _ in range(2))
    assert save_bytes(first[1]) == save_bytes(second[1]) and first[2] == second[2]
    assert first[1]["arch"]["history"] == 3
    assert first[1]["predictor"]["net.0.weight"].shape[1] == 3 * (8 + 2 + 10) + 2
