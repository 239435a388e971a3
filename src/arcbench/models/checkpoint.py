"""Checkpoints in the released JEPA-WM layout, for official and local models alike.

A released file is a `torch.save` dict with `predictor`, `proprio_encoder` (or `state_encoder`),
optionally `action_encoder` (DINO-WM), `opt`, `scaler` and `epoch`. Loading strips `module.`
prefixes, renames `state_encoder` to `proprio_encoder`, ignores the optimiser state, and checks
every key and shape against the model built from the configured dims, naming whatever does not
match. Local models are saved in the same layout plus an `arch` block (encoder and predictor
dims) and the dataset's normalisation `stats`, so one loader and one scorer serve both.
The encoder lives in a separate file in DINOv2's own key layout.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import torch
from torch import nn

from arcbench.infra.errors import ArcbenchError


class CheckpointError(ArcbenchError):
    """A checkpoint whose layout, keys or shapes do not match the expected model."""


def _strip(state: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    out = {}
    for key, value in state.items():
        key = key.removeprefix("module.")
        key = (
            "proprio_encoder." + key.removeprefix("state_encoder.")
            if key.startswith("state_encoder.")
            else key
        )
        out[key] = value
    return out


def load_file(path: str | Path) -> dict[str, Any]:
    """torch.load on the CPU, tensors and plain containers only (as the releases are)."""
    try:
        return torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # a truncated or foreign file: say which
        raise CheckpointError(
            f"{path}: not a loadable checkpoint ({type(err).__name__}: {err})"
        ) from err


def load_into(module: nn.Module, state: dict[str, torch.Tensor], source: str) -> None:
    """Load `state` into `module` after checking every key and shape; the error names them."""
    state = _strip(state)
    expected = module.state_dict()
    missing = sorted(set(expected) - set(state))
    unexpected = sorted(set(state) - set(expected))
    wrong = [
        f"{k}: expected shape {tuple(expected[k].shape)}, got {tuple(state[k].shape)}"
        for k in sorted(set(expected) & set(state))
        if tuple(expected[k].shape) != tuple(state[k].shape)
    ]
    problems = [f"missing key {k} (expected shape {tuple(expected[k].shape)})" for k in missing]
    problems += [f"unexpected key {k} (shape {tuple(state[k].shape)})" for k in unexpected]
    problems += wrong
    if problems:
        raise CheckpointError(
            f"{source}: {len(problems)} mismatch(es) with the configured model:\n  "
            + "\n  ".join(problems)
        )
    module.load_state_dict(state, strict=True)


def released_parts(path: str | Path, ckpt: Any = None) -> dict[str, Any]:
    """The parts of a released (or local) predictor checkpoint, `state_encoder` renamed
    (`ckpt`: the file's contents where the caller has read them already)."""
    ckpt = load_file(path) if ckpt is None else ckpt
    if not isinstance(ckpt, dict):
        raise CheckpointError(f"{path}: expected a dict checkpoint, got {type(ckpt).__name__}")
    if "proprio_encoder" not in ckpt and "state_encoder" in ckpt:
        ckpt["proprio_encoder"] = ckpt.pop("state_encoder")
    for key in ("predictor", "proprio_encoder"):
        if key not in ckpt:
            raise CheckpointError(f"{path}: missing top-level key '{key}' (keys: {sorted(ckpt)})")
    return ckpt


def save_bytes(parts: dict[str, Any]) -> bytes:
    """A checkpoint dict as bytes (torch's zip format; no timestamps, so deterministic)."""
    sink = io.BytesIO()
    torch.save(parts, sink)
    return sink.getvalue()
