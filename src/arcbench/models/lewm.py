"""The `lewm` family: a small end-to-end JEPA in the LeWorldModel recipe, sized for the CPU.

Why it exists: the JEPA-WM-layout stand-in freezes a small ViT pre-trained from scratch, and a
latent space learnt that way does not make distance mean progress, so the closed loop sits at the
floor offline. LeWorldModel (Maes et al., 2026) trains encoder and predictor together from pixels
with two losses only, next-embedding prediction and SIGReg (`arcbench.models.sigreg`), which is
the case of having no pretrained encoder: ours offline.

One global latent per frame (LeWM's CLS token; here a strided CNN, cheaper than a ViT on 64-px
frames on a CPU) goes through an MLP projector with BatchNorm1d, the space SIGReg shapes and the
planner compares. The predictor is an action-conditioned MLP on the current latent and the
normalised proprio (proprio carries the velocity a single frame cannot), predicting the next
latent and proprio as residuals; it is unrolled autoregressively over the plan's chunks. With
`history` H > 1 it also reads the H - 1 chunks before the current one (each chunk's start latent,
proprio and executed model action) with a valid flag per slot: a fixed-candidate anchor and an
episode's first plan have no past, and their slots are zeros flagged invalid (`Past.empty`);
training draws how many past slots are valid, so the model learns both cases. At H = 1 the
network, its inputs and its training draws are those of the history-free model.

As a world model it satisfies `PlanningWorldModel` with one token (N = 1): `encode` gives
[B, 1, D], `proprio_features` the normalised proprio [B, 1, P], so the planning objectives
(`official_l2`: MSE of the final latent to the goal's plus alpha times the proprio MSE), the
fixed-candidate scorers, the closed loop and the diagnosis take it as they take the others.

Checkpoint layout (two files, as the other local models): the encoder file holds `encoder` and
`projector` state dicts; the predictor file holds `predictor`, `arch` (with `family: lewm`) and
the dataset's normalisation `stats`, which `arcbench.models.world_model.load_world_model` reads
to build this model.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from arcbench.models.checkpoint import CheckpointError, load_file, load_into
from arcbench.models.normalisation import Normalisation

FAMILY = "lewm"


@dataclass(frozen=True)
class LeWMConfig:
    """The dims of one model; `arch` in its checkpoint."""

    image_size: int
    action_dim: int  # frameskip x the env's action dims (one model action is a chunk)
    proprio_dim: int
    channels: tuple[int, ...]  # stride-2 4x4 convolutions (64 px -> 4 px with four)
    hidden: int  # the encoder's global feature (LeWM's CLS token)
    latent: int  # the projector's output: what SIGReg shapes and the planner compares
    pred_hidden: int
    pred_depth: int  # linear layers of the predictor MLP
    history: int = 1  # chunks the predictor reads: the current one and history - 1 before it
    family: str = field(default=FAMILY)

    @classmethod
    def from_dict(cls, arch: dict[str, Any]) -> LeWMConfig:
        return cls(**{**arch, "channels": tuple(arch["channels"])})

    def as_dict(self) -> dict[str, Any]:
        return {**asdict(self), "channels": list(self.channels)}


def normalise_frames(images: torch.Tensor) -> torch.Tensor:
    """uint8 [B, H, W, 3] -> float [B, 3, H, W] in [-1, 1]."""
    return images.permute(0, 3, 1, 2).float().div(127.5).sub(1.0)


class Encoder(nn.Module):
    """Frames -> one global feature each: strided convolutions, then a linear layer."""

    def __init__(self, config: LeWMConfig) -> None:
        super().__init__()
        layers: list[nn.Module] = []
        width, size = 3, config.image_size
        for channels in config.channels:
            layers += [nn.Conv2d(width, channels, 4, stride=2, padding=1), nn.GELU()]
            width, size = channels, size // 2
        if size < 1:
            raise CheckpointError(
                f"lewm encoder: {len(config.channels)} stride-2 layers do not fit "
                f"{config.image_size}-px frames"
            )
        self.convs = nn.Sequential(*layers)
        self.out = nn.Linear(width * size * size, config.hidden)

    def forward(self, frames: torch.Tensor) -> torch.Tensor:
        return self.out(self.convs(frames).flatten(1))


class Projector(nn.Module):
    """LeWM's projector: Linear, BatchNorm1d, GELU, Linear; the latent SIGReg regularises."""

    def __init__(self, config: LeWMConfig) -> None:
        super().__init__()
        self.net = nn.Sequential(
            nn.Linear(config.hidden, config.hidden),
            nn.BatchNorm1d(config.hidden),
            nn.GELU(),
            nn.Linear(config.hidden, config.latent),
        )

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        return self.net(features)


@dataclass(frozen=True)
class Past:
    """The predictor's past slots, oldest first: latents [B, H-1, D], proprio [B, H-1, P], the
    model action executed from each [B, H-1, A] and whether the slot holds a real chunk [B, H-1]
    (invalid slots are zeros)."""

    z: torch.Tensor
    p: torch.Tensor
    a: torch.Tensor
    valid: torch.Tensor

    @classmethod
    def empty(cls, config: LeWMConfig, batch: int, device: str = "cpu") -> Past:
        """No past at all (a fixed-candidate anchor, an episode's first plan)."""
        slots = config.history - 1

        def zeros(width: int) -> torch.Tensor:
            return torch.zeros(batch, slots, width, device=device)

        valid = torch.zeros(batch, slots, device=device)
        return cls(zeros(config.latent), zeros(config.proprio_dim), zeros(config.action_dim), valid)

    def expand(self, batch: int) -> Past:
        """One context's past for `batch` samples."""
        return Past(*(t.expand(batch, *t.shape[1:]) for t in (self.z, self.p, self.a, self.valid)))

    def features(self) -> torch.Tensor:
        """[B, (H-1) x (D + P + A + 1)]: each slot masked by its flag, then the flag."""
        slots = torch.cat([self.z, self.p, self.a], dim=-1) * self.valid[..., None]
        return torch.cat([slots, self.valid[..., None]], dim=-1).flatten(1)

    def shifted(self, z: torch.Tensor, p: torch.Tensor, a: torch.Tensor) -> Past:
        """The past one chunk later: the oldest slot dropped, (z, p, a) appended as valid."""
        one = torch.ones_like(self.valid[:, :1])
        return Past(
            torch.cat([self.z[:, 1:], z[:, None]], 1),
            torch.cat([self.p[:, 1:], p[:, None]], 1),
            torch.cat([self.a[:, 1:], a[:, None]], 1),
            torch.cat([self.valid[:, 1:], one], 1),
        )


class Predictor(nn.Module):
    """(past slots, latent, proprio, model action) -> the next (latent, proprio), as residuals."""

    def __init__(self, config: LeWMConfig) -> None:
        super().__init__()
        width = config.latent + config.proprio_dim
        layers: list[nn.Module] = []
        inputs = width + config.action_dim
        inputs += (config.history - 1) * (inputs + 1)
        for _ in range(config.pred_depth - 1):
            layers += [nn.Linear(inputs, config.pred_hidden), nn.GELU()]
            inputs = config.pred_hidden
        layers.append(nn.Linear(inputs, width))
        self.net = nn.Sequential(*layers)
        self.config = config
        self.latent = config.latent

    def forward(
        self, z: torch.Tensor, p: torch.Tensor, a: torch.Tensor, past: Past | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        parts = [z, p, a] if past is None else [past.features(), z, p, a]
        delta = self.net(torch.cat(parts, dim=-1))
        return z + delta[..., : self.latent], p + delta[..., self.latent :]

    def unroll(
        self, z: torch.Tensor, p: torch.Tensor, actions: torch.Tensor, past: Past | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """From z [B, D], p [B, P] through model actions [H, B, A], the past sliding along the
        unroll (no past: every slot invalid): every step's prediction, [H, B, D] and [H, B, P]."""
        if self.config.history > 1 and past is None:
            past = Past.empty(self.config, z.shape[0], str(z.device))
        out_z, out_p = [], []
        for a in actions:
            z_next, p_next = self(z, p, a, past)
            if past is not None:
                past = past.shifted(z, p, a)
            z, p = z_next, p_next
            out_z.append(z)
            out_p.append(p)
        return torch.stack(out_z), torch.stack(out_p)


@dataclass
class LeWorldModel:
    """A trained `lewm` model as the audit and the planner use it (frozen, eval mode)."""

    config: LeWMConfig
    encoder: Encoder
    projector: Projector
    predictor: Predictor
    stats: dict[str, Any]
    alpha: float = 0.1
    device: str = "cpu"

    def __post_init__(self) -> None:
        for module in (self.encoder, self.projector, self.predictor):
            module.to(self.device).eval().requires_grad_(False)
        self._norm = Normalisation.from_stats(self.stats, 5)

    @property
    def image_size(self) -> int:
        return self.config.image_size

    @property
    def history(self) -> int:
        """Chunks the predictor reads (1: the current observation only)."""
        return self.config.history

    @torch.inference_mode()
    def past_context(self, images: np.ndarray, proprio: np.ndarray, actions: np.ndarray) -> Past:
        """An episode's executed past, oldest first - the start frame [C, H, W, 3] and raw
        proprio [C, p] of each of its last C <= history - 1 chunks and the env actions executed
        in each [C, frameskip, a] - as one context's past slots, the missing ones invalid."""
        config, n = self.config, len(images)
        past = Past.empty(config, 1, self.device)
        if n == 0 or config.history == 1:
            return past
        if n > config.history - 1 or len(proprio) != n or len(actions) != n:
            raise ValueError(
                f"lewm past: {n} frames, {len(proprio)} proprio, {len(actions)} chunks for "
                f"at most {config.history - 1} slots"
            )
        fill = slice(config.history - 1 - n, None)
        past.z[0, fill] = self.encode(images)[:, 0]
        past.p[0, fill] = self.proprio_features(proprio)[:, 0]
        past.a[0, fill] = self.model_actions(actions.reshape(1, -1, actions.shape[-1]))[:, 0]
        past.valid[0, fill] = 1.0
        return past

    @property
    def normalisation(self) -> Normalisation:
        """The model-action units it was trained in (its dataset's statistics)."""
        return self._norm

    @torch.inference_mode()
    def encode(self, images: np.ndarray, batch: int = 256) -> torch.Tensor:
        """uint8 RGB [B, H, W, 3] at the model's image size -> latents [B, 1, D]."""
        out = []
        for lo in range(0, len(images), batch):
            x = torch.from_numpy(np.ascontiguousarray(images[lo : lo + batch])).to(self.device)
            out.append(self.projector(self.encoder(normalise_frames(x))))
        return torch.cat(out)[:, None]

    @torch.inference_mode()
    def proprio_features(self, proprio: np.ndarray) -> torch.Tensor:
        """Raw proprio [B, p] -> normalised, [B, 1, p] (the planner's proprio term)."""
        x = torch.from_numpy(self._norm.proprio(proprio, np.float32)).to(self.device)
        return x[:, None]

    def model_actions(self, actions: np.ndarray) -> torch.Tensor:
        """Env-unit actions [C, T, a] -> normalised model actions [T / frameskip, C, A]."""
        return self._norm.unroll_actions(actions, self.device)

    @torch.inference_mode()
    def final_latents(
        self,
        ctx_v: torch.Tensor,
        ctx_p: torch.Tensor,
        actions: torch.Tensor,
        past: Past | None = None,
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Context [B, 1, *], model actions [H, B, A] (and the context's past, one per batch
        row or one for all; none: no past) -> the latent and proprio predicted after the last
        action, [B, 1, *] each."""
        if past is not None:
            past = past.expand(ctx_v.shape[0])
        z, p = self.predictor.unroll(ctx_v[:, 0], ctx_p[:, 0], actions.to(ctx_v.dtype), past)
        return z[-1][:, None], p[-1][:, None]


def checkpoint_parts(
    config: LeWMConfig,
    encoder: Encoder,
    projector: Projector,
    predictor: Predictor,
    stats: dict[str, Any],
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The encoder file's and the predictor file's parts (contiguous tensors: the saved bytes
    do not depend on views)."""

    def state(module: nn.Module) -> dict[str, torch.Tensor]:
        return {k: v.contiguous() for k, v in module.state_dict().items()}

    encoder_parts = {"encoder": state(encoder), "projector": state(projector)}
    predictor_parts = {"predictor": state(predictor), "arch": config.as_dict(), "stats": stats}
    return encoder_parts, predictor_parts


def load(
    encoder_path: str | Path,
    predictor_path: str | Path,
    parts: dict[str, Any],
    alpha: float,
    device: str = "cpu",
) -> LeWorldModel:
    """A `lewm` model from its two files (`parts`: the predictor file's, already read)."""
    config = LeWMConfig.from_dict(parts["arch"])
    encoder_parts = load_file(encoder_path)
    for key in ("encoder", "projector"):
        if key not in encoder_parts:
            raise CheckpointError(
                f"{encoder_path}: a lewm encoder file needs top-level '{key}' "
                f"(keys: {sorted(encoder_parts)})"
            )
    encoder, projector, predictor = Encoder(config), Projector(config), Predictor(config)
    load_into(encoder, encoder_parts["encoder"], f"{encoder_path} ['encoder']")
    load_into(projector, encoder_parts["projector"], f"{encoder_path} ['projector']")
    load_into(predictor, parts["predictor"], f"{predictor_path} ['predictor']")
    return LeWorldModel(config, encoder, projector, predictor, parts["stats"], alpha, device)
