"""The released checkpoint layout: round trip, `module.`/`state_encoder` handling, named errors."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from arcbench.models.checkpoint import CheckpointError, load_into, released_parts, save_bytes
from arcbench.models.predictor_adaln import AdaLNConfig, AdaLNPredictor, ProprioEncoder

SMALL = AdaLNConfig(
    enc_dim=16,
    pred_dim=16,
    proprio_emb_dim=8,
    action_dim=10,
    proprio_dim=4,
    depth=1,
    num_heads=2,
    grid=(2, 2),
)


def _released(
    path: Path,
    predictor: AdaLNPredictor,
    proprio: ProprioEncoder,
    proprio_key: str = "proprio_encoder",
) -> None:
    """A file laid out as the releases are: DDP prefixes, optimiser state, scaler, epoch."""
    parts = {
        "predictor": {f"module.{k}": v for k, v in predictor.state_dict().items()},
        proprio_key: {f"module.{k}": v for k, v in proprio.state_dict().items()},
        "opt": {"state": {}, "param_groups": [{"lr": 1e-4}]},
        "scaler": None,
        "epoch": 50,
    }
    path.write_bytes(save_bytes(parts))


@pytest.mark.parametrize("proprio_key", ["proprio_encoder", "state_encoder"])
def test_round_trip_in_the_released_layout(tmp_path: Path, proprio_key: str) -> None:
    torch.manual_seed(0)
    predictor, proprio = AdaLNPredictor(SMALL), ProprioEncoder(4, 8)
    _released(tmp_path / "ck.pth.tar", predictor, proprio, proprio_key)
    parts = released_parts(tmp_path / "ck.pth.tar")
    assert parts["epoch"] == 50
    loaded, loaded_p = AdaLNPredictor(SMALL), ProprioEncoder(4, 8)
    load_into(loaded, parts["predictor"], "ck")
    load_into(loaded_p, parts["proprio_encoder"], "ck")
    for a, b in zip(loaded.state_dict().values(), predictor.state_dict().values(), strict=True):
        torch.testing.assert_close(a, b, rtol=0, atol=0)


def test_a_wrong_shape_is_named(tmp_path: Path) -> None:
    predictor = AdaLNPredictor(SMALL)
    _released(tmp_path / "ck.pth.tar", predictor, ProprioEncoder(4, 8))
    wider = AdaLNPredictor(AdaLNConfig(**{**SMALL.__dict__, "action_dim": 20}))
    with pytest.raises(
        CheckpointError,
        match=r"(?s)ck.pth.tar: 1 mismatch.*action_encoder.weight: expected shape \(24, 20\), got \(24, 10\)",
    ):
        load_into(
            wider,
            released_parts(tmp_path / "ck.pth.tar")["predictor"],
            str(tmp_path / "ck.pth.tar"),
        )


def test_missing_parts_and_foreign_files_are_named(tmp_path: Path) -> None:
    (tmp_path / "no_pred.pth").write_bytes(save_bytes({"proprio_encoder": {}, "epoch": 1}))
    with pytest.raises(CheckpointError, match="missing top-level key 'predictor'"):
        released_parts(tmp_path / "no_pred.pth")
    (tmp_path / "junk.pth").write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match=r"junk\.pth: not a loadable checkpoint"):
        released_parts(tmp_path / "junk.pth")
    predictor = AdaLNPredictor(SMALL)
    state = predictor.state_dict()
    state.pop("predictor_norm.bias")
    state["extra.weight"] = torch.zeros(1)
    with pytest.raises(
        CheckpointError, match=r"(?s)missing key predictor_norm.bias.*unexpected key extra.weight"
    ):
        load_into(AdaLNPredictor(SMALL), state, "x")


def test_saved_bytes_are_deterministic() -> None:
    def build() -> dict:
        torch.manual_seed(1)
        return {"predictor": AdaLNPredictor(SMALL).state_dict(), "epoch": 3}

    assert save_bytes(build()) == save_bytes(build())
