"""V-JEPA encoder parity against the official jepa-wms computation (tests/data/parity, seeded
synthetic weights; subsets of ../shared/reference/parity). Our state dict must have the
released key names and shapes (the recipe's keys, in order) and reproduce the official tokens
within 5e-5 absolute on unit-std tokens, at the frame path JEPA-WM uses and at the position
cases (another resolution, another build size, a video clip)."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

import numpy as np
import pytest
import torch

from arcbench.models.checkpoint import CheckpointError
from arcbench.models.vjepa import (
    VARIANTS,
    VJepaConfig,
    VJepaEncoder,
    encode_frames,
    frame_tokens,
    load_released,
    preprocess,
)

DATA = Path(__file__).resolve().parents[1] / "data" / "parity"
ATOL = 5e-5


@cache
def parity(name: str) -> dict[str, np.ndarray]:
    return dict(np.load(DATA / f"{name}.npz"))


def recipe(encoder: VJepaEncoder, seed: int) -> None:
    """The parity set's weights: sorted keys, one generator; 1-D `*weight` -> 1 + 0.02 r, else
    0.02 r (written in place: ViT-g has a billion parameters)."""
    generator = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for key, tensor in sorted(encoder.state_dict(keep_vars=True).items()):
            r = torch.randn(tensor.shape, generator=generator)
            tensor.copy_(1 + 0.02 * r if tensor.ndim == 1 and key.endswith("weight") else 0.02 * r)


def build(name: str, img_size: int | None = None) -> VJepaEncoder:
    config = VARIANTS[name]
    if img_size is not None:
        config = type(config)(**{**config.as_dict(), "img_size": img_size})
    with torch.device("meta"):  # no default init: the recipe writes every entry
        model = VJepaEncoder(config)
    model = model.to_empty(device="cpu").eval()
    recipe(model, int(parity(name)["seed"]))
    return model


@pytest.fixture(scope="module", params=list(VARIANTS))
def built(request: pytest.FixtureRequest) -> tuple[str, dict, VJepaEncoder]:
    """One encoder at a time (pytest groups the tests by it): ViT-g alone holds 4 GB."""
    return request.param, parity(request.param), build(request.param)


def _frames(u8: np.ndarray, size: int | None) -> torch.Tensor:
    """[B, T, 3, H, W] uint8 -> normalised [B*T, 3, S, S] (resized to `size` if given)."""
    frames = torch.from_numpy(u8).flatten(0, 1)
    return preprocess(frames, size or frames.shape[-1])


def _check(ours: torch.Tensor, expected: np.ndarray) -> None:
    error = float((ours - torch.from_numpy(expected)).abs().max())
    assert error < ATOL, error


def test_state_dict_has_the_released_keys_shapes_and_recipe_sums(built: tuple) -> None:
    _, data, model = built
    state = model.state_dict()
    assert sorted(state) == json.loads(str(data["keys"]))
    assert [list(state[k].shape) for k in sorted(state)] == json.loads(str(data["shapes"]))
    sums = [float(state[k].double().sum()) for k in sorted(state)]
    np.testing.assert_allclose(sums, data["param_sums"], rtol=1e-9, atol=1e-9)


@torch.inference_mode()
def test_frame_tokens_match_the_official_encoder(built: tuple) -> None:
    """The frame path of every JEPA-WM V-JEPA config: resize to 256, normalise, duplicate."""
    _, data, model = built
    frames = _frames(data["frames_u8"], 256)
    _check(frame_tokens(model, frames)[:, ::8], data["tokens"][0, 0][None])
    if "frames_enc_u8" in data:  # 224-px frames upsampled to 256 first
        enc = frame_tokens(model, _frames(data["frames_enc_u8"], 256))
        _check(enc[:, ::8], data["tokens_enc"][0])
    # normalize_reps: what ViT-g's world models receive; the ViT-L configs leave it off
    reps = encode_frames(model, frames)
    if not model.config.normalize_reps:
        reps = torch.nn.functional.layer_norm(reps, reps.shape[-1:], eps=1e-5)
    _check(reps[0, ::8], data["tokens_normreps_b0t0"])


@torch.inference_mode()
def test_positions_at_another_resolution_build_and_clip_length(built: tuple) -> None:
    """Frames fed straight in at another size. V-JEPA 2: the RoPE rows and columns scaled by
    build grid / input grid (16/14 at 224 px, 4 at 64 px; whole with a 224 build). V-JEPA 1:
    the stored table resized trilinearly by scale factor. And a 4-frame clip: consecutive
    frame pairs are the tubelets (time positions 0, 1)."""
    name, data, model = built
    res2 = frame_tokens(model, _frames(data["frames_res2_u8"], None))
    if model.config.version == 1:
        table = model.position_table(2, 256, 256)
        assert table.shape == (1, 256, 1024)
        _check(table[0, :4], data["pos_embed_interp_256_slice"])
        _check(res2[:, ::8], data["tokens_res2"][0])
    else:
        step = 8 if res2.shape[1] > 16 else 1
        _check(res2[:, ::step], data["tokens_res2_grid16"][0])
    if "tokens_res2_gridN" in data:
        wide = frame_tokens(build(name, 224), _frames(data["frames_res2_u8"], None))
        _check(wide[:, ::8], data["tokens_res2_gridN"][0])
    if "frames_video_u8" in data:
        clip = _frames(data["frames_video_u8"], None).reshape(1, 4, 3, 256, 256).transpose(1, 2)
        _check(model(clip).reshape(1, 2, 256, -1)[:, :, ::8], data["tokens_video"])


# -- loading the released layouts (reduced depth: the layout, not the size, is under test) -----
def _small(name: str, **changes: object) -> VJepaConfig:
    return VJepaConfig(**{**VARIANTS[name].as_dict(), "depth": 2, **changes})


def _release(tmp_path: Path, model: VJepaEncoder, extra: dict | None = None) -> Path:
    state = {f"module.backbone.{k}": v for k, v in model.state_dict().items()}
    path = tmp_path / "encoder.pth.tar"
    torch.save({"encoder": {**state, **(extra or {})}, "epoch": 300, "opt": {}}, path)
    return path


@pytest.mark.parametrize("name", ["vjepa1_vitl16", "vjepa2_vitg16"])
def test_a_released_layout_loads_exactly(tmp_path: Path, name: str) -> None:
    model = VJepaEncoder(_small(name))
    recipe(model, 1)
    loaded = load_released(_release(tmp_path, model), _small(name))
    for key, value in model.state_dict().items():
        assert torch.equal(loaded.state_dict()[key], value), key


def test_v2_releases_may_carry_a_pos_embed_that_rope_does_not_use(tmp_path: Path) -> None:
    model = VJepaEncoder(_small("vjepa2_vitl16"))
    extra = {"module.backbone.pos_embed": torch.zeros(1, 2048, 1024)}
    load_released(_release(tmp_path, model, extra), _small("vjepa2_vitl16"))


def test_layout_errors_name_the_file_key_and_shapes(tmp_path: Path) -> None:
    built_at_256 = VJepaEncoder(_small("vjepa1_vitl16", img_size=256))  # 2048 position rows
    path = _release(tmp_path, built_at_256)
    with pytest.raises(CheckpointError, match=r"(?s)encoder\.pth\.tar \['encoder'\].*pos_embed: "
                       r"expected shape \(1, 1568, 1024\), got \(1, 2048, 1024\)"):  # fmt: skip
        load_released(path, _small("vjepa1_vitl16"))
    with pytest.raises(CheckpointError, match=r"missing key blocks\.2\.norm1\.weight"):
        load_released(path, _small("vjepa1_vitl16", depth=3, img_size=256))
    torch.save({"target_encoder": {}}, tmp_path / "bare.pt")
    with pytest.raises(
        CheckpointError,
        match=r"bare\.pt: expected a V-JEPA release .*'encoder'\), got \['target_encoder'\]",
    ):
        load_released(tmp_path / "bare.pt", _small("vjepa2_vitl16"))


@torch.inference_mode()
def test_patch_tokens_resize_to_the_build_size_as_jepa_wm_does() -> None:
    """The world model's call on 64-px frames: normalise then resize equals JEPA-WM's resize
    then normalise (both linear), up to float rounding."""
    model = VJepaEncoder(_small("vjepa2_vitl16")).eval()
    recipe(model, 2)
    u8 = torch.randint(0, 256, (2, 3, 64, 64), generator=torch.Generator().manual_seed(3))
    ours = model.patch_tokens(preprocess(u8, 64))
    torch.testing.assert_close(ours, frame_tokens(model, preprocess(u8, 256)), atol=1e-4, rtol=0)
