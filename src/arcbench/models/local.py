"""The local stand-in world models as the DAG builds them: from a dataset and the rule's
settings to checkpoint parts in the released layouts.

The training algorithms are in `arcbench.models.train`; this module decides what they are fed
(frames, normalised model actions and proprio) and what is saved (the DINOv2 encoder layout; the
released JEPA-WM predictor layout plus `arch` and the dataset's `stats`), so the workflow's
scripts stay a few lines and this is unit-tested without Snakemake.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import torch

from arcbench.infra.resume import Resume
from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig
from arcbench.models.normalisation import Normalisation
from arcbench.models.predictor_adaln import AdaLNConfig, AdaLNPredictor, ProprioEncoder
from arcbench.models.train import (
    encode_frames,
    pretrain_encoder,
    pretrain_video_encoder,
    random_encoder,
    train_predictor,
)

Progress = Callable[[int], object] | None


def encoder_steps(settings: dict[str, Any]) -> int:
    """Optimiser steps of one encoder's pre-training (0 for the random-init control)."""
    return settings["steps"] if settings["objective"] != "none" else 0


def train_local_encoder(
    images: np.ndarray,
    settings: dict[str, Any],
    progress: Progress = None,
    resume: Resume | None = None,
) -> DinoVisionTransformer:
    """Pre-train one encoder variant on a dataset's images [trajectories, frames, H, W, 3]:
    `image` (masked latents vs an EMA target, on frames), `video` (two-frame clips with tube
    masks) or `none` (the random-init frozen control). `resume`: the job's, where the loop keeps
    its state."""
    config = ViTConfig(**settings["arch"])
    steps, batch, lr, seed, device = (
        settings[k] for k in ("steps", "batch", "lr", "seed", "device")
    )
    objective = settings["objective"]
    if objective == "image":
        frames = images.reshape(-1, *images.shape[-3:])
        return pretrain_encoder(frames, config, steps, batch, lr, seed, progress, device, resume)
    if objective == "video":
        return pretrain_video_encoder(
            images, config, steps, batch, lr, seed, progress, device, resume
        )
    return random_encoder(config, seed)


def state_parts(module: torch.nn.Module) -> dict[str, torch.Tensor]:
    """A module's state dict with contiguous tensors (the saved bytes do not depend on views)."""
    return {k: v.contiguous() for k, v in module.state_dict().items()}


def predictor_steps(data: dict[str, np.ndarray], settings: dict[str, Any]) -> int:
    """Optimiser steps of one predictor's training (for the progress bar)."""
    trajectories, frames = data["images"].shape[:2]
    windows = trajectories * (frames - settings["hist"] - settings["rollout_steps"] + 1)
    return settings["epochs"] * max(1, windows // settings["batch"])


def training_arrays(data: dict[str, np.ndarray], stats: dict[str, Any]) -> tuple[np.ndarray, ...]:
    """A dataset's model actions and proprio in the units the model is trained in (its stats)."""
    norm = Normalisation.from_stats(stats)
    return norm.actions(data["actions"]).astype(np.float32), norm.proprio(data["proprio"]).astype(
        np.float32
    )


def fit_predictor(
    latents: np.ndarray,
    actions: np.ndarray,
    proprio: np.ndarray,
    predictor: torch.nn.Module,
    config: Any,
    settings: dict[str, Any],
    progress: Progress = None,
    resume: Resume | None = None,
) -> tuple[torch.nn.Module, ProprioEncoder]:
    """Train a built predictor (either family; `config` gives its proprio dims) and a fresh
    proprio encoder on a dataset's frozen latents and `training_arrays`, with the settings'
    recipe and budget: the one training call of the local and the encoder-swap predictors."""
    return train_predictor(
        latents,
        proprio,
        actions,
        predictor,
        ProprioEncoder(config.proprio_dim, config.proprio_emb_dim),
        settings["epochs"],
        settings["batch"],
        settings["lr"],
        settings["seed"],
        hist=settings["hist"],
        rollout_steps=settings["rollout_steps"],
        progress=progress,
        device=settings["device"],
        resume=resume,
    )


def train_local_predictor(
    data: dict[str, np.ndarray],
    stats: dict[str, Any],
    encoder_state: dict[str, torch.Tensor],
    settings: dict[str, Any],
    progress: Progress = None,
    resume: Resume | None = None,
) -> dict[str, Any]:
    """Train the AdaLN predictor on the frozen encoder's latents of a dataset; the checkpoint
    parts in the released layout, plus `arch` and the dataset's normalisation `stats`.
    `resume`: the job's, where the training loop keeps its state."""
    encoder_arch = settings["encoder_arch"]
    encoder = DinoVisionTransformer(ViTConfig(**encoder_arch))
    encoder.load_state_dict(encoder_state)
    latents = encode_frames(encoder, data["images"], device=settings["device"])
    actions, proprio = training_arrays(data, stats)
    grid = encoder_arch["img_size"] // encoder_arch["patch_size"]
    config = AdaLNConfig(
        enc_dim=encoder_arch["embed_dim"],
        action_dim=actions.shape[-1],
        proprio_dim=proprio.shape[-1],
        grid=(grid, grid),
        **settings["arch"],
    )
    predictor, proprio_encoder = fit_predictor(
        latents, actions, proprio, AdaLNPredictor(config), config, settings, progress, resume
    )
    return {
        "predictor": state_parts(predictor),
        "proprio_encoder": state_parts(proprio_encoder),
        "opt": None,
        "scaler": None,
        "epoch": settings["epochs"],
        "arch": {
            "encoder": encoder_arch,
            "predictor": config.as_dict(),
            "image_size": encoder_arch["img_size"],
        },
        "stats": stats,
    }
