"""Training a `lewm` model end to end: encoder, projector and predictor together, from pixels,
with LeWorldModel's two losses only.

Each step draws `batch` windows of `rollout_steps + 1` frames (with the model actions between
them) from the dataset, encodes every frame (the projector's BatchNorm sees the whole batch),
unrolls the predictor from the window's first latent and proprio through its actions, and takes

    loss = mean over steps of [MSE(z_pred, z) + MSE(p_pred, p)] + weight * SIGReg(z)

with no stop-gradient and no EMA target: the targets are the same encoder's latents, and SIGReg
on the batch of latents is what prevents the collapse a JEPA trained this way would otherwise
find (tests/models/test_lewm_training.py shows it). A multi-step unroll trains the predictor on
its own outputs, as the planner uses it (six chunks). The learning rate warms up linearly for 10%
of the steps, then follows a cosine.

Everything is drawn from `torch.Generator`s seeded by the config seed; with the thread count fixed
and deterministic algorithms on, the same dataset and settings give the same bytes. The loop keeps
its state in the job's resume folder (`arcbench.models.training_state`) `KEEPS` times, so a stopped
job goes on where it was and ends with the same weights. The validation split (the dataset's last
`val_fraction` of trajectories, never trained on) gives the one-step and rollout prediction errors
reported with the checkpoint.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from arcbench.infra.resume import Resume
from arcbench.models.lewm import (
    Encoder,
    LeWMConfig,
    Past,
    Predictor,
    Projector,
    checkpoint_parts,
    normalise_frames,
)
from arcbench.models.local import training_arrays
from arcbench.models.sigreg import sigreg
from arcbench.models.train import init_weights
from arcbench.models.training_state import TrainingState

Progress = Callable[[int], object] | None
KEEPS = 10  # how many times the loop keeps its state (at even steps)


@dataclass(frozen=True)
class LeWMSettings:
    """The recipe and budget of one training run (the rule's `settings`)."""

    arch: dict[str, Any]  # LeWMConfig fields other than image_size, action_dim, proprio_dim
    steps: int
    batch: int
    lr: float
    rollout_steps: int
    sigreg_weight: float
    projections: int
    knots: int
    val_fraction: float
    seed: int
    device: str = "cpu"

    @classmethod
    def from_dict(cls, settings: dict[str, Any]) -> LeWMSettings:
        return cls(**settings)


def _split(n_traj: int, val_fraction: float) -> int:
    """How many leading trajectories are trained on (at least one is held out)."""
    return max(1, min(n_traj - 1, round(n_traj * (1 - val_fraction))))


def _embed(encoder: Encoder, projector: Projector, images: torch.Tensor) -> torch.Tensor:
    """uint8 [B, F, H, W, 3] -> latents [B, F, D]."""
    b, f = images.shape[:2]
    return projector(encoder(normalise_frames(images.flatten(0, 1)))).view(b, f, -1)


def window_loss(
    predictor: Predictor,
    z: torch.Tensor,
    p: torch.Tensor,
    a: torch.Tensor,
    valid: torch.Tensor | None = None,
) -> torch.Tensor:
    """The prediction loss of windows: z [B, S+R+1, D], p [B, S+R+1, P], a [B, S+R, A], the
    first S = history - 1 frames the past (`valid` [B, S] says which are real), unrolled from
    frame S: mean squared error of latent and proprio at each of the R steps."""
    slots = 0 if valid is None else valid.shape[1]
    past = None
    if valid is not None:
        past = Past(z[:, :slots], p[:, :slots], a[:, :slots], valid)
    pred_z, pred_p = predictor.unroll(z[:, slots], p[:, slots], a[:, slots:].transpose(0, 1), past)
    return F.mse_loss(pred_z, z[:, slots + 1 :].transpose(0, 1)) + F.mse_loss(
        pred_p, p[:, slots + 1 :].transpose(0, 1)
    )


def window_frames(
    starts: np.ndarray, slots: int, span: int, keep: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray | None]:
    """Frame indices [B, slots + span + 1] of windows starting at `starts` [B] with `slots`
    past frames before them (clipped at the trajectory's first frame), and which past slots are
    valid [B, slots]: inside the trajectory and, where `keep` [B] is given, among the `keep`
    most recent (training's draw of how much past a sample has). No slots: no flags."""
    frames = starts[:, None] + np.arange(-slots, span + 1)[None]
    if not slots:
        return frames, None
    valid = frames[:, :slots] >= 0
    if keep is not None:
        valid &= np.arange(slots)[None] >= slots - keep[:, None]
    return np.maximum(frames, 0), valid


def _batch_loss(
    modules: tuple[Encoder, Projector, Predictor],
    tensors: tuple[torch.Tensor, ...],
    windows: np.ndarray,
    settings: LeWMSettings,
    gen: torch.Generator,
) -> torch.Tensor:
    """One step's loss: `batch` windows drawn from `gen` (with history, also how many of each
    window's past slots are kept), their frames encoded, the unroll's prediction loss plus the
    weighted SIGReg of every latent of the batch."""
    encoder, projector, predictor = modules
    images, proprio, actions = tensors
    span, device = settings.rollout_steps, settings.device
    slots = predictor.config.history - 1
    pick = torch.randint(len(windows), (settings.batch,), generator=gen).numpy()
    keep = torch.randint(slots + 1, (settings.batch,), generator=gen).numpy() if slots else None
    traj = windows[pick, :1]
    start, valid = window_frames(windows[pick, 1], slots, span, keep)
    z = _embed(encoder, projector, images[traj, start].to(device))
    p, a = proprio[traj, start].to(device), actions[traj, start[:, :-1]].to(device)
    flags = None if valid is None else torch.from_numpy(valid).float().to(device)
    reg = sigreg(z.flatten(0, 1), settings.projections, gen, settings.knots)
    return window_loss(predictor, z, p, a, flags) + settings.sigreg_weight * reg


def _lr(base: float, step: int, total: int) -> float:
    warm = max(1, total // 10)
    return base * min(1.0, (step + 1) / warm) * 0.5 * (1 + math.cos(math.pi * step / total))


@torch.no_grad()
def prediction_errors(
    modules: tuple[Encoder, Projector, Predictor],
    images: np.ndarray,
    proprio: np.ndarray,
    actions: np.ndarray,
    rollout_steps: int,
    device: str = "cpu",
) -> dict[str, float]:
    """Held-out errors of a model (eval mode) on every window of `rollout_steps + 1` frames of
    the given trajectories: one-step and final-step latent MSE, relative to the latents'
    variance (1.0 = no better than predicting the mean), and proprio MSE in normalised units."""
    encoder, projector, predictor = modules
    for module in modules:
        module.eval()
    n, frames = images.shape[:2]
    z = torch.cat(
        [
            _embed(encoder, projector, torch.from_numpy(images[i : i + 16]).to(device))
            for i in range(0, n, 16)
        ]
    )
    p = torch.from_numpy(proprio).to(device)
    a = torch.from_numpy(actions).to(device)
    slots = predictor.config.history - 1
    # windows start-major (every trajectory's window at start 0, then at 1, ...)
    index, valid = window_frames(np.arange(frames - rollout_steps), slots, rollout_steps)

    def windows(x: torch.Tensor, cols: np.ndarray) -> torch.Tensor:
        return x[:, cols].transpose(0, 1).flatten(0, 1)

    zw, pw, aw = windows(z, index), windows(p, index), windows(a, index[:, :-1])
    past = None
    if valid is not None:
        flags = torch.from_numpy(valid).float().to(device).repeat_interleave(n, 0)
        past = Past(zw[:, :slots], pw[:, :slots], aw[:, :slots], flags)
    zw, pw, aw = zw[:, slots:], pw[:, slots:], aw[:, slots:]
    pred_z, pred_p = predictor.unroll(zw[:, 0], pw[:, 0], aw.transpose(0, 1), past)
    target_z = zw[:, 1:].transpose(0, 1)
    variance = z.flatten(0, 1).var(0).mean()
    return {
        "val_latent_mse_1": float(((pred_z[0] - target_z[0]) ** 2).mean() / variance),
        "val_latent_mse_final": float(((pred_z[-1] - target_z[-1]) ** 2).mean() / variance),
        "val_proprio_mse_final": float(((pred_p[-1] - pw[:, -1]) ** 2).mean()),
        "latent_variance": float(variance),
    }


def train_lewm(
    data: dict[str, np.ndarray],
    stats: dict[str, Any],
    settings: LeWMSettings,
    progress: Progress = None,
    resume: Resume | None = None,
) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    """Train on a dataset (`arcbench.pools.datasets` layout) with its normalisation `stats`:
    the encoder file's parts, the predictor file's parts, and a training report (the held-out
    prediction errors and the train/validation split)."""
    actions, proprio = training_arrays(data, stats)
    images = data["images"]
    config = LeWMConfig(
        image_size=int(images.shape[-2]),
        action_dim=int(actions.shape[-1]),
        proprio_dim=int(proprio.shape[-1]),
        **settings.arch,
    )
    gen = torch.Generator().manual_seed(settings.seed)
    encoder, projector, predictor = Encoder(config), Projector(config), Predictor(config)
    modules = (encoder, projector, predictor)
    for module in modules:
        init_weights(module, gen)
        module.to(settings.device).train()
    params = [param for module in modules for param in module.parameters()]
    opt = torch.optim.AdamW(params, lr=settings.lr, weight_decay=0.01)
    train_n = _split(len(images), settings.val_fraction)
    span = settings.rollout_steps
    windows = np.array(
        [(t, s) for t in range(train_n) for s in range(images.shape[1] - span)], dtype=np.int64
    )
    parts = {"encoder": encoder, "projector": projector, "predictor": predictor}
    state = TrainingState(resume, parts, opt, gen, "steps")
    every = max(1, settings.steps // KEEPS)
    first = state.restore() * every
    if progress is not None and first:
        progress(first)
    tensors = tuple(torch.from_numpy(x) for x in (images, proprio, actions))
    for step in range(first, settings.steps):
        loss = _batch_loss(modules, tensors, windows, settings, gen)
        for group in opt.param_groups:
            group["lr"] = _lr(settings.lr, step, settings.steps)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        if (step + 1) % every == 0:
            state.keep((step + 1) // every)
        if progress is not None:
            progress(1)
    held_out = (images[train_n:], proprio[train_n:], actions[train_n:])
    report = prediction_errors(modules, *held_out, span, settings.device)
    report.update({"train_trajectories": train_n, "val_trajectories": len(images) - train_n})
    for module in modules:
        module.cpu().eval()
    encoder_parts, predictor_parts = checkpoint_parts(config, *modules, stats)
    return encoder_parts, predictor_parts, report
