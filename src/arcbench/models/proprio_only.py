"""The `proprio_only` control: the end-to-end JEPA's predictor with the image input removed.

Why it exists: a `lewm` model reads the proprio as well as the frame, is trained with a proprio
loss, and plans with `official_l2` (latent MSE plus alpha times the proprio MSE). Where the
proprio is the whole simulator state (PointMaze's `[x, y, vx, vy]`), the closed loop could
succeed on the proprio alone. This control answers that by measurement: the same predictor
network (`arcbench.models.lewm.Predictor`) with a zero-width latent, so it sees the normalised
proprio and the model action only, trained on lewm's dataset with lewm's recipe and budget
(`lewm`'s settings, passed through unchanged), and planned with `proprio_l2`. Whatever it
reaches, a state model reaches without pixels.

It never reads an image: `encode` returns a zero-width latent [B, 1, 0] whatever the frames
hold (a test corrupts them), so the planner's visual term has nothing to compare.

Checkpoint layout: one predictor file with `predictor`, `arch` (with `family: proprio_only`)
and the dataset's normalisation `stats`; there is no encoder file.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from arcbench.infra.resume import Resume
from arcbench.models.checkpoint import load_into
from arcbench.models.lewm import LeWMConfig, LeWorldModel, Past, Predictor
from arcbench.models.lewm_training import KEEPS, LeWMSettings, window_frames
from arcbench.models.lewm_training import _lr as learning_rate
from arcbench.models.lewm_training import _split as train_split
from arcbench.models.local import training_arrays
from arcbench.models.normalisation import Normalisation
from arcbench.models.train import init_weights
from arcbench.models.training_state import TrainingState

FAMILY = "proprio_only"


def config_of(
    settings: LeWMSettings, image_size: int, action_dim: int, proprio_dim: int
) -> LeWMConfig:
    """lewm's predictor dims (hidden width, depth, history) with a zero-width latent and no
    encoder: the recipe stays matched when lewm's changes."""
    arch = settings.arch
    return LeWMConfig(
        image_size=image_size,
        action_dim=action_dim,
        proprio_dim=proprio_dim,
        channels=(),
        hidden=0,
        latent=0,
        pred_hidden=int(arch["pred_hidden"]),
        pred_depth=int(arch["pred_depth"]),
        history=int(arch.get("history", 1)),
        family=FAMILY,
    )


def _no_latent(p: torch.Tensor) -> torch.Tensor:
    """The zero-width latent beside proprio [..., P]: [..., 0]."""
    return p.new_zeros(*p.shape[:-1], 0)


def window_loss(
    predictor: Predictor, p: torch.Tensor, a: torch.Tensor, valid: torch.Tensor | None
) -> torch.Tensor:
    """The proprio prediction loss of windows: p [B, S+R+1, P], a [B, S+R, A], the first S
    frames the past, unrolled from frame S (lewm's window loss without its latent term)."""
    slots = 0 if valid is None else valid.shape[1]
    z = _no_latent(p)
    past = None if valid is None else Past(z[:, :slots], p[:, :slots], a[:, :slots], valid)
    _, pred_p = predictor.unroll(z[:, slots], p[:, slots], a[:, slots:].transpose(0, 1), past)
    return F.mse_loss(pred_p, p[:, slots + 1 :].transpose(0, 1))


@torch.no_grad()
def prediction_errors(
    predictor: Predictor, proprio: np.ndarray, actions: np.ndarray, rollout_steps: int
) -> dict[str, float]:
    """Held-out proprio MSE (normalised units) after one step and after `rollout_steps`, on
    every window of the given trajectories, each window starting with no past."""
    predictor.eval()
    frames = proprio.shape[1]
    index, _ = window_frames(np.arange(frames - rollout_steps), 0, rollout_steps)
    p = torch.from_numpy(proprio)[:, index].flatten(0, 1)
    a = torch.from_numpy(actions)[:, index[:, :-1]].flatten(0, 1)
    _, pred_p = predictor.unroll(_no_latent(p[:, 0]), p[:, 0], a.transpose(0, 1), None)
    target = p[:, 1:].transpose(0, 1)
    return {
        "val_proprio_mse_1": float(((pred_p[0] - target[0]) ** 2).mean()),
        "val_proprio_mse_final": float(((pred_p[-1] - target[-1]) ** 2).mean()),
    }


def train_proprio_only(
    data: dict[str, np.ndarray],
    stats: dict[str, Any],
    settings: LeWMSettings,
    image_size: int,
    progress: Callable[[int], object] | None = None,
    resume: Resume | None = None,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Train on lewm's dataset (`actions` and `proprio`; its frames are never read) with lewm's
    settings (steps, batch, lr and its schedule, unroll length, validation split, seed): the
    predictor file's parts and a training report (held-out proprio errors, the split).
    `image_size` is only the size the planner renders observations at, which it ignores."""
    actions, proprio = training_arrays(data, stats)
    config = config_of(settings, image_size, actions.shape[-1], proprio.shape[-1])
    gen = torch.Generator().manual_seed(settings.seed)
    predictor = Predictor(config)
    init_weights(predictor, gen)
    predictor.to(settings.device).train()
    opt = torch.optim.AdamW(predictor.parameters(), lr=settings.lr, weight_decay=0.01)
    train_n, span = train_split(len(proprio), settings.val_fraction), settings.rollout_steps
    windows = np.array(
        [(t, s) for t in range(train_n) for s in range(proprio.shape[1] - span)], dtype=np.int64
    )
    state = TrainingState(resume, {"predictor": predictor}, opt, gen, "steps")
    every = max(1, settings.steps // KEEPS)
    first = state.restore() * every
    if progress is not None and first:
        progress(first)
    p_all, a_all = torch.from_numpy(proprio), torch.from_numpy(actions)
    slots = config.history - 1
    for step in range(first, settings.steps):
        pick = torch.randint(len(windows), (settings.batch,), generator=gen).numpy()
        keep = torch.randint(slots + 1, (settings.batch,), generator=gen).numpy() if slots else None
        traj = windows[pick, :1]
        start, valid = window_frames(windows[pick, 1], slots, span, keep)
        flags = None if valid is None else torch.from_numpy(valid).float().to(settings.device)
        p = p_all[traj, start].to(settings.device)
        a = a_all[traj, start[:, :-1]].to(settings.device)
        loss = window_loss(predictor, p, a, flags)
        for group in opt.param_groups:
            group["lr"] = learning_rate(settings.lr, step, settings.steps)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        if (step + 1) % every == 0:
            state.keep((step + 1) // every)
        if progress is not None:
            progress(1)
    predictor.cpu()
    report = prediction_errors(predictor, proprio[train_n:], actions[train_n:], span)
    report.update({"train_trajectories": train_n, "val_trajectories": len(proprio) - train_n})
    state_dict = {k: v.contiguous() for k, v in predictor.state_dict().items()}
    return {"predictor": state_dict, "arch": config.as_dict(), "stats": stats}, report


@dataclass
class ProprioOnlyModel(LeWorldModel):
    """A trained control as the planner uses it (frozen, eval mode): a `lewm` model with no
    encoder and no projector, whose latent is zero-width. Everything else - the proprio
    features, the action units, the unroll, the past - is lewm's own."""

    def __post_init__(self) -> None:
        self.predictor.to(self.device).eval().requires_grad_(False)
        self._norm = Normalisation.from_stats(self.stats, 5)

    def encode(self, images: np.ndarray, batch: int = 256) -> torch.Tensor:
        """Frames [B, H, W, 3] -> the zero-width latent [B, 1, 0]: the frames are never read."""
        return torch.zeros(len(images), 1, 0, device=self.device)


def load(
    encoder_path: str | Path | None,
    predictor_path: str | Path,
    parts: dict[str, Any],
    alpha: float,
    device: str = "cpu",
) -> ProprioOnlyModel:
    """A control from its predictor file (`parts`, already read); it has no encoder file."""
    config = LeWMConfig.from_dict(parts["arch"])
    predictor = Predictor(config)
    load_into(predictor, parts["predictor"], f"{predictor_path} ['predictor']")
    return ProprioOnlyModel(config, None, None, predictor, parts["stats"], alpha, device)
