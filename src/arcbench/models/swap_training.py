"""The official encoder swap's world models: a DINO-WM predictor trained on a released, frozen
backbone (DINOv2 ViT-S/14, V-JEPA 1 ViT-L, V-JEPA 2 ViT-L or ViT-g; `arcbench.models.backbones`).

The paper's encoder-swap models are not released, so the DAG trains them: the offline dataset's
frames are re-rendered from its states at the official image size (the size scoring renders at,
so training and scoring see the same pixels), encoded once by the frozen backbone through the
world model's own `patch_tokens`, and the predictor is trained on those latents with the local
models' recipe (`arcbench.models.train.train_predictor`: teacher forcing plus the 2-step
rollout loss, the same budget for every backbone). The checkpoint is the released DINO-WM layout
(`predictor`, `action_encoder`, `proprio_encoder`) plus `arch` and the dataset's `stats`, so
`load_world_model` serves it like any other.

At the released dims this is GPU work: a ViT-L encodes ~1.4 frames/s and a ViT-g ~0.4 frames/s
on 2 CPU cores (bench/bench_backbones.py), and the cached latents take frames x 256 x width x 4 B
(4.6 GB for the default Push-T dataset under a ViT-L).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from arcbench.envs.base import Env
from arcbench.infra.resume import Resume
from arcbench.models.backbones import token_grid
from arcbench.models.local import Progress, fit_predictor, state_parts, training_arrays
from arcbench.models.predictor_dinowm import DinoWMConfig, DinoWMPredictor
from arcbench.models.train import encode_frames
from arcbench.models.world_model import load_encoder


def rendered_frames(env: Env, states: np.ndarray, image_size: int) -> np.ndarray:
    """The dataset's model frames (every `frameskip`-th state of [N, T + 1, S]) rendered at
    `image_size`: uint8 [N, T // frameskip + 1, H, W, 3]."""
    frames = states[:, :: env.frameskip]
    flat = env.render(frames.reshape(-1, frames.shape[-1]), image_size)
    return flat.reshape(*frames.shape[:2], *flat.shape[1:])


def encoded_frames(
    encoder: torch.nn.Module, images: np.ndarray, batch: int, device: str, progress: Progress
) -> np.ndarray:
    """uint8 [N, F, H, W, 3] -> float32 latents [N, F, tokens, width], `batch` frames at a
    time with progress (a released encoder takes seconds per frame on a CPU)."""
    flat = images.reshape(-1, *images.shape[-3:])
    out = []
    for lo in range(0, len(flat), batch):
        out.append(encode_frames(encoder, flat[lo : lo + batch], batch, device))
        if progress is not None:
            progress(len(out[-1]))
    tokens = np.concatenate(out)
    return tokens.reshape(*images.shape[:2], *tokens.shape[-2:])


def train_swap_predictor(
    data: dict[str, np.ndarray],
    stats: dict[str, Any],
    encoder_path: str,
    env: Env,
    settings: dict[str, Any],
    progress: tuple[Progress, Progress] = (None, None),
    resume: Resume | None = None,
) -> dict[str, Any]:
    """Train the DINO-WM predictor of `settings["arch"]` on the frozen released encoder at
    `encoder_path`; the checkpoint parts in the released DINO-WM layout plus `arch` and
    `stats`. `progress`: callbacks for frames encoded, then optimiser steps. `resume`: the
    job's, where the training loop keeps its state (the encoding is redone on a rerun)."""
    arch = settings["arch"]
    dims = {k: v for k, v in arch["predictor"].items() if k != "family"}
    config = DinoWMConfig(**{**dims, "grid": tuple(dims["grid"])})
    tokens = token_grid(arch["encoder"], arch["image_size"]) ** 2, arch["encoder"]["embed_dim"]
    if tokens != (config.patches, config.enc_dim):  # checked before the (long) encoding
        raise ValueError(
            f"encoder {encoder_path} gives tokens {tokens}, the predictor's arch "
            f"expects ({config.patches}, {config.enc_dim})"
        )
    encoder = load_encoder(encoder_path, arch["encoder"])
    images = rendered_frames(env, data["states"], arch["image_size"])
    latents = encoded_frames(
        encoder, images, settings["encode_batch"], settings["device"], progress[0]
    )
    del encoder, images
    actions, proprio = training_arrays(data, stats)
    predictor, proprio_encoder = fit_predictor(
        latents, actions, proprio, DinoWMPredictor(config), config, settings, progress[1], resume
    )
    return {
        "predictor": state_parts(predictor.predictor),
        "action_encoder": state_parts(predictor.action_encoder),
        "proprio_encoder": state_parts(proprio_encoder),
        "opt": None,
        "scaler": None,
        "epoch": settings["epochs"],
        "arch": arch,
        "stats": stats,
    }
