"""The official encoder swap's predictor: trained on a released V-JEPA encoder's frozen latents of
frames re-rendered from the dataset's states, saved in the DINO-WM layout that the shared
loader serves, deterministic."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from arcbench.envs.registry import make_env
from arcbench.models.checkpoint import save_bytes
from arcbench.models.swap_training import rendered_frames, train_swap_predictor
from arcbench.models.vjepa import VJepaConfig, VJepaEncoder
from arcbench.models.world_model import load_world_model
from arcbench.pools.datasets import DatasetSpec, generate

ENCODER = VJepaConfig(version=2, embed_dim=64, depth=1, num_heads=1, mlp_hidden=64, input_size=64)
PREDICTOR = {"family": "dino_wm", "depth": 1, "num_heads": 2, "dim_head": 8, "mlp_dim": 16,
             "num_frames": 4, "proprio_emb_dim": 4, "action_emb_dim": 4}  # fmt: skip


def _settings(grid: int = 4) -> dict:
    arch = {
        "encoder": {**ENCODER.as_dict(), "family": "vjepa"},
        "predictor": {**PREDICTOR, "enc_dim": 64, "action_dim": 10, "proprio_dim": 4,
                      "grid": [grid, grid]},
        "image_size": 32,
    }  # fmt: skip
    return {"arch": arch, "epochs": 1, "batch": 2, "lr": 1e-3, "hist": 2, "rollout_steps": 2,
            "encode_batch": 5, "seed": 0, "device": "cpu"}  # fmt: skip


@pytest.fixture(scope="module")
def setup(tmp_path_factory: pytest.TempPathFactory) -> tuple:
    torch.manual_seed(0)
    folder = tmp_path_factory.mktemp("swap")
    encoder = VJepaEncoder(ENCODER)
    release = {"encoder": {f"module.backbone.{k}": v for k, v in encoder.state_dict().items()}}
    (folder / "vitl.pt").write_bytes(save_bytes(release))
    env = make_env("pointmaze", {"grid_k": 4})
    data = generate(env, DatasetSpec("pointmaze", 2, 20, 16), 0)
    stats = {"action_mean": [0.0] * 10, "action_std": [1.0] * 10, "proprio_mean": [0.0] * 4,
             "proprio_std": [1.0] * 4, "frameskip": 5}  # fmt: skip
    return folder, env, data, stats


def test_frames_are_re_rendered_from_the_datasets_states(setup: tuple) -> None:
    _, env, data, _ = setup
    assert np.array_equal(rendered_frames(env, data["states"], 16), data["images"])
    assert rendered_frames(env, data["states"], 32).shape == (2, 5, 32, 32, 3)


def test_the_trained_predictor_loads_as_a_world_model_and_is_deterministic(setup: tuple) -> None:
    folder, env, data, stats = setup
    steps: list[int] = []
    run = train_swap_predictor(data, stats, str(folder / "vitl.pt"), env, _settings(),
                               (None, steps.append))  # fmt: skip
    again = train_swap_predictor(data, stats, str(folder / "vitl.pt"), env, _settings())
    assert save_bytes(run) == save_bytes(again) and sum(steps) == 2
    assert set(run) >= {"predictor", "action_encoder", "proprio_encoder", "arch", "stats"}
    (folder / "predictor.pth").write_bytes(save_bytes(run))
    model = load_world_model(folder / "vitl.pt", folder / "predictor.pth", {})
    z = model.encode(rendered_frames(env, data["states"][:1, :1], 32)[0])
    assert z.shape == (1, 16, 64)


def test_a_predictor_grid_that_the_encoder_does_not_give_is_refused(setup: tuple) -> None:
    folder, env, data, stats = setup
    with pytest.raises(ValueError, match=r"vitl.pt gives tokens .* expects \(64, 64\)"):
        train_swap_predictor(data, stats, str(folder / "vitl.pt"), env, _settings(grid=8))
