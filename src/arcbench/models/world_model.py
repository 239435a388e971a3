"""A frozen world model as the audit uses it: encode observations, unroll candidates, score.

One class serves local and official models, and both predictor families (JEPA-WM's AdaLN and
DINO-WM's ViT, selected by `arch.predictor.family`): an encoder in DINOv2's layout plus a
predictor checkpoint in the released layout, with the normalisation statistics (the local
dataset's, or the released `DATA_STATS` from config) and the planning settings (alpha,
context window).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from arcbench.infra.errors import ConfigError
from arcbench.models.checkpoint import CheckpointError, load_file, load_into, released_parts
from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig, normalise_images
from arcbench.models.normalisation import Normalisation
from arcbench.models.predictor_adaln import AdaLNConfig, AdaLNPredictor, ProprioEncoder
from arcbench.models.predictor_dinowm import DinoWMConfig, DinoWMPredictor
from arcbench.models.rollout import unroll
from arcbench.models.vjepa import VJepaConfig, VJepaEncoder, load_released

# Model families with a loader of their own, by the `family` of their checkpoint's `arch`:
# imported by name, so that their modules are part of the code fingerprint of the jobs of their
# models only (the workflow adds them, common.smk `MODEL_MODULES`), and an edit to one reruns
# its own chain, not every score and episode job of the stand-ins.
FAMILY_LOADERS = {"lewm": "arcbench.models.lewm", "proprio_only": "arcbench.models.proprio_only"}


@dataclass
class WorldModel:
    encoder: DinoVisionTransformer | VJepaEncoder  # the same `patch_tokens` call
    predictor: nn.Module  # AdaLNPredictor or DinoWMPredictor: the same call
    proprio_encoder: ProprioEncoder
    stats: dict[str, list[float]]
    image_size: int
    frameskip: int = 5
    alpha: float = 0.1
    ctxt_window: int = 2
    device: str = "cpu"

    def __post_init__(self) -> None:
        for module in (self.encoder, self.predictor, self.proprio_encoder):
            module.to(self.device).eval().requires_grad_(False)
        self._norm = Normalisation.from_stats(self.stats, self.frameskip)

    @property
    def normalisation(self) -> Normalisation:
        """The model-action units this model was trained in (its dataset's or DATA_STATS)."""
        return self._norm

    @property
    def tokens(self) -> int:
        grid = self.predictor.config.grid
        return grid[0] * grid[1]

    @torch.inference_mode()
    def encode(self, images: np.ndarray, batch: int = 64) -> torch.Tensor:
        """uint8 RGB [B, H, W, 3] at the model's image size -> patch tokens [B, N, E]."""
        out = []
        for lo in range(0, len(images), batch):
            x = torch.from_numpy(np.ascontiguousarray(images[lo : lo + batch])).to(self.device)
            out.append(self.encoder.patch_tokens(normalise_images(x)))
        return torch.cat(out)

    @torch.inference_mode()
    def proprio_features(self, proprio: np.ndarray) -> torch.Tensor:
        """Raw proprio [B, p] -> normalised -> per-patch features [B, N, P]."""
        x = torch.from_numpy(self._norm.proprio(proprio, np.float32)).to(self.device)
        return self.proprio_encoder(x[:, None], self.tokens)[:, 0]

    def model_actions(self, actions: np.ndarray) -> torch.Tensor:
        """Env-unit actions [C, T, a] -> normalised model actions [T / frameskip, C, frameskip * a]
        ("(f d)": the frameskip env actions of a chunk concatenated, f outer)."""
        return self._norm.unroll_actions(actions, self.device)

    @torch.inference_mode()
    def final_latents(
        self, ctx_v: torch.Tensor, ctx_p: torch.Tensor, actions: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Context [B, N, *] (one row per candidate), model actions [H, B, A] -> the predicted
        visual and proprio latents after the last action, [B, N, *] each."""
        vis, prop = unroll(self.predictor, ctx_v, ctx_p, actions, self.ctxt_window)
        return vis[-1], prop[-1]


def load_encoder(path: str | Path, arch: dict[str, Any]) -> DinoVisionTransformer | VJepaEncoder:
    """The frozen encoder of `arch` (`family`: `dinov2`, the default, in DINOv2's own key
    layout; or `vjepa`, a released V-JEPA encoder file, `arcbench.models.vjepa`)."""
    dims = {k: v for k, v in arch.items() if k != "family"}
    if arch.get("family", "dinov2") == "vjepa":
        return load_released(path, VJepaConfig(**dims))
    encoder = DinoVisionTransformer(ViTConfig(**dims))
    load_into(encoder, load_file(path), f"{path} (encoder)")
    return encoder


def load_world_model(
    encoder_path: str | Path | None,
    predictor_path: str | Path,
    settings: dict[str, Any],
    device: str = "cpu",
) -> Any:
    """Build a world model from an encoder file (DINOv2 layout) and a predictor checkpoint.

    A local checkpoint carries its own `arch` and `stats`; for an official one they come from
    `settings` (config: the released dims and DATA_STATS). A checkpoint whose `arch` names the
    family of `FAMILY_LOADERS` (`lewm`: the end-to-end JEPA; `proprio_only`: its control, which
    has no encoder file, `encoder_path` None) is built by that module's `load`; every model
    returned satisfies `arcbench.models.plugins.PlanningWorldModel`.
    """
    ckpt = load_file(predictor_path)
    family = (ckpt.get("arch") or {}).get("family") if isinstance(ckpt, dict) else None
    if family in FAMILY_LOADERS:
        module = importlib.import_module(FAMILY_LOADERS[family])
        return module.load(
            encoder_path, predictor_path, ckpt, float(settings.get("alpha", 0.1)), device
        )
    if encoder_path is None:
        raise ConfigError(f"{predictor_path}: a model of family {family!r} needs an encoder file")
    parts = released_parts(predictor_path, ckpt)
    arch = parts.get("arch") or settings.get("arch")
    stats = parts.get("stats") or settings.get("data_stats")
    if arch is None:
        raise ConfigError(
            f"{predictor_path}: no `arch` block in the checkpoint and none configured (official.<env>.arch)"
        )
    if stats is None or any(v is None for v in stats.values()):
        raise ConfigError(
            f"{predictor_path}: normalisation statistics incomplete (official.<env>.data_stats: {stats}); "
            "the released DATA_STATS must be configured for official models"
        )
    encoder = load_encoder(encoder_path, arch["encoder"])
    predictor, pred_cfg = load_predictor(predictor_path, parts, arch["predictor"])
    proprio = ProprioEncoder(pred_cfg.proprio_dim, pred_cfg.proprio_emb_dim)
    load_into(proprio, parts["proprio_encoder"], f"{predictor_path} ['proprio_encoder']")
    return WorldModel(
        encoder=encoder,
        predictor=predictor,
        proprio_encoder=proprio,
        stats=stats,
        image_size=int(arch["image_size"]),
        frameskip=int(stats.get("frameskip", 5)),
        alpha=float(settings.get("alpha", 0.1)),
        ctxt_window=int(settings.get("ctxt_window", 2)),
        device=device,
    )


def load_predictor(
    predictor_path: str | Path, parts: dict[str, Any], arch: dict[str, Any]
) -> tuple[nn.Module, AdaLNConfig | DinoWMConfig]:
    """The predictor of a checkpoint's parts, by `arch.family`: DINO-WM's ViT (with its
    top-level `action_encoder`) or JEPA-WM's AdaLN (the default); and its config."""
    dims = {k: v for k, v in arch.items() if k != "family"}
    predictor: nn.Module
    if arch.get("family", "adaln") == "dino_wm":
        pred_cfg: AdaLNConfig | DinoWMConfig = DinoWMConfig(**{**dims, "grid": tuple(dims["grid"])})
        predictor = DinoWMPredictor(pred_cfg)
        load_into(predictor.predictor, parts["predictor"], f"{predictor_path} ['predictor']")
        if "action_encoder" not in parts:
            raise CheckpointError(
                f"{predictor_path}: a DINO-WM checkpoint needs a top-level 'action_encoder'"
            )
        load_into(
            predictor.action_encoder,
            parts["action_encoder"],
            f"{predictor_path} ['action_encoder']",
        )
    else:
        pred_cfg = AdaLNConfig.from_dict(dims)
        predictor = AdaLNPredictor(pred_cfg)
        load_into(predictor, parts["predictor"], f"{predictor_path} ['predictor']")
    return predictor, pred_cfg
