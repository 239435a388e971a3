"""The `lewm` family: a small end-to-end JEPA in the LeWorldModel recipe, sized for the CPU.

Why it exists: the JEPA-WM-layout stand-in freezes a small ViT pre-trained from scratch, and a
latent space learnt that way does not make distance mean progress, so the closed loop sits at the
floor offline. LeWorldModel (Maes et al., 2026) trains encoder and predictor together from pixels
with two losses only, next-embedding prediction and SIGReg (`arcbench.models.sigreg`), which is
the case of having no pretrained encoder: ours offline.

One global latent per frame (LeWM's CLS token; here a strided CNN, cheaper than a ViT on 64-px
frames on a CPU) goes through an MLP projector with BatchNorm1d, the space SIGReg shapes and the
planner compares. The predictor is an action-conditioned MLP on the current latent and the
normalised proprio (history 1 with proprio: a fixed-candidate anchor has no past, and proprio
carries the velocity a single frame cannot), predicting the next latent and proprio as residuals;
it is unrolled autoregressively over the plan's chunks.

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


class Predictor(nn.Module):
    """(latent, proprio, model action) -> the next (latent, proprio), as residuals."""

    def __init__(self, config: LeWMConfig) -> None:
        super().__init__()
        width = config.latent + config.proprio_dim
        layers: list[nn.Module] = []
        inputs = width + config.action_dim
        for _ in range(config.pred_depth - 1):
            layers += [nn.Linear(inputs, config.pred_hidden), nn.GELU()]
            inputs = config.pred_hidden
        layers.append(nn.Linear(inputs, width))
        self.net = nn.Sequential(*layers)
        self.latent = config.latent

    def forward(
        self, z: torch.Tensor, p: torch.Tensor, a: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        delta = self.net(torch.cat([z, p, a], dim=-1))
        return z + delta[..., : self.latent], p + delta[..., self.latent :]

    def unroll(
        self, z: torch.Tensor, p: torch.Tensor, actions: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """From z [B, D], p [B, P] through model actions [H, B, A]: every step's prediction,
        [H, B, D] and [H, B, P]."""
        out_z, out_p = [], []
        for a in actions:
            z, p = self(z, p, a)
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
        self, ctx_v: torch.Tensor, ctx_p: torch.Tensor, actions: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Context [B, 1, *], model actions [H, B, A] -> the latent and proprio predicted
        after the last action, [B, 1, *] each."""
        z, p = self.predictor.unroll(ctx_v[:, 0], ctx_p[:, 0], actions.to(ctx_v.dtype))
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
