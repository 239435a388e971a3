"""V-JEPA 1 and V-JEPA 2 vision transformers as JEPA-WM uses them: frozen frame encoders.

Our own implementation, key-compatible with the released encoders (V-JEPA 1 `vitl16.pth.tar`,
V-JEPA 2 `vitl.pt` / `vitg.pt`), and numerically matched to jepa-wms' copies of them (parity
data in tests/data/parity). What is easy to get wrong, each pinned by a parity case:

- a single image is encoded as a two-frame tubelet of itself (the frame repeated on a new
  time axis), never zero-padded; JEPA-WM resizes every frame to the build size (256) first;
- V-JEPA 2 has no absolute positions: a 3-D RoPE on q and k (head dims 0-19 tubelet, 20-39 row,
  40-59 column, 60-63 not rotated) with the *tiled* frequency table (the predictor's quirk,
  `predictor_adaln.rope_tables`), and row/column positions multiplied by build grid / input
  grid (jepa-wms' copy; upstream vjepa2 does not rescale);
- V-JEPA 1 is built for 224 px x 16 frames whatever the config says, and its (8, 14, 14)
  `pos_embed` is resized trilinearly by *scale factor* (T/2/8, H/16/14, W/16/14), so a single
  duplicated frame gets the mean of time slots 3 and 4;
- ViT-g has 22 heads of 64 and an MLP of 6144, and its configs add `normalize_reps` (an
  affine-free LayerNorm, eps 1e-5, over the encoder's output: the world model's, not the
  encoder's, so `encode_frames` applies it).

The output is the patch tokens after the final LayerNorm, [B, N, D], no CLS, no pooling.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path

import torch
import torch.nn.functional as F
from torch import nn

from arcbench.models import dinov2
from arcbench.models.checkpoint import CheckpointError, load_file, load_into
from arcbench.models.dinov2 import IMAGENET_MEAN, IMAGENET_STD, Mlp
from arcbench.models.predictor_adaln import pair_partner, rope_tables

PATCH, TUBELET = 16, 2


@dataclass(frozen=True)
class VJepaConfig:
    """One released encoder's architecture. `img_size` is the build size: V-JEPA 2's RoPE grid
    (img_size // 16) and, for V-JEPA 1, the stored position table (always 224 in jepa-wms)."""

    version: int  # 1 or 2
    embed_dim: int = 1024
    depth: int = 24
    num_heads: int = 16
    mlp_hidden: int = 4096
    img_size: int = 256
    num_frames: int = 16
    normalize_reps: bool = False
    input_size: int = 256  # JEPA-WM resizes every frame to its data.img_size first

    def as_dict(self) -> dict:
        return asdict(self)


VARIANTS = {  # the released encoders, as JEPA-WM's configs build them
    "vjepa1_vitl16": VJepaConfig(version=1, img_size=224),
    "vjepa2_vitl16": VJepaConfig(version=2),
    "vjepa2_vitg16": VJepaConfig(
        version=2, embed_dim=1408, depth=40, num_heads=22, mlp_hidden=6144, normalize_reps=True
    ),
}


class PatchEmbed3D(nn.Module):
    def __init__(self, dim: int) -> None:
        super().__init__()
        self.proj = nn.Conv3d(
            3, dim, kernel_size=(TUBELET, PATCH, PATCH), stride=(TUBELET, PATCH, PATCH)
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """[B, 3, T, H, W] -> [B, (T/2)(H/16)(W/16), D] in (tubelet, row, column) order."""
        return self.proj(x).flatten(2).transpose(1, 2)


class Attention(dinov2.Attention):
    """DINOv2's attention (same keys: qkv with bias, proj), with V-JEPA 2's RoPE on q and k
    when `tables` are given (V-JEPA 1 passes None)."""

    def forward(self, x: torch.Tensor, tables: tuple | None = None) -> torch.Tensor:
        b, n, c = x.shape
        q, k, v = self.qkv(x).reshape(b, n, 3, self.heads, c // self.heads).permute(2, 0, 3, 1, 4)
        if tables is not None:
            cos, sin = tables
            q, k = q * cos + pair_partner(q) * sin, k * cos + pair_partner(k) * sin
        out = F.scaled_dot_product_attention(q, k, v)
        return self.proj(out.transpose(1, 2).reshape(b, n, c))


class Block(nn.Module):
    def __init__(self, config: VJepaConfig) -> None:
        super().__init__()
        dim = config.embed_dim
        self.norm1 = nn.LayerNorm(dim, eps=1e-6)
        self.attn = Attention(dim, config.num_heads)
        self.norm2 = nn.LayerNorm(dim, eps=1e-6)
        self.mlp = Mlp(dim, config.mlp_hidden)

    def forward(self, x: torch.Tensor, tables: tuple | None) -> torch.Tensor:
        x = x + self.attn(self.norm1(x), tables)
        return x + self.mlp(self.norm2(x))


class VJepaEncoder(nn.Module):
    """A V-JEPA 1 or 2 video ViT, with the released checkpoints' key names."""

    def __init__(self, config: VJepaConfig) -> None:
        super().__init__()
        self.config = config
        self.patch_embed = PatchEmbed3D(config.embed_dim)
        if config.version == 1:
            grid = config.img_size // PATCH
            slots = config.num_frames // TUBELET * grid * grid
            self.pos_embed = nn.Parameter(
                torch.zeros(1, slots, config.embed_dim), requires_grad=False
            )
        self.blocks = nn.ModuleList(Block(config) for _ in range(config.depth))
        self.norm = nn.LayerNorm(config.embed_dim, eps=1e-6)

    def position_table(self, frames: int, height: int, width: int) -> torch.Tensor:
        """V-JEPA 1: the stored (t, h, w) table resized to the input's token grid, trilinear
        by scale factor (align_corners False), unchanged only at the build size."""
        c = self.config
        grid, slots = c.img_size // PATCH, c.num_frames // TUBELET
        if (frames, height, width) == (c.num_frames, c.img_size, c.img_size):
            return self.pos_embed
        table = self.pos_embed.reshape(1, slots, grid, grid, -1).permute(0, 4, 1, 2, 3)
        scale = (frames / TUBELET / slots, height / PATCH / grid, width / PATCH / grid)
        table = F.interpolate(table, scale_factor=scale, mode="trilinear", align_corners=False)
        return table.permute(0, 2, 3, 4, 1).flatten(1, 3)

    def rope(self, frames: int, height: int, width: int, dtype: torch.dtype) -> tuple:
        """V-JEPA 2: RoPE tables of the token grid, rows and columns scaled by build grid /
        input grid (jepa-wms' copy)."""
        t, h, w = frames // TUBELET, height // PATCH, width // PATCH
        grid = self.config.img_size // PATCH
        tt, rr, cc = torch.meshgrid(
            torch.arange(t, dtype=torch.float32),
            torch.arange(h, dtype=torch.float32) * (grid / h),
            torch.arange(w, dtype=torch.float32) * (grid / w),
            indexing="ij",
        )
        positions = torch.stack([tt, rr, cc], dim=-1).reshape(-1, 3)
        return rope_tables(positions, self.config.embed_dim // self.config.num_heads, dtype)

    def patch_tokens(self, images: torch.Tensor) -> torch.Tensor:
        """The world models' call (as `DinoVisionTransformer.patch_tokens`): normalised images
        [B, 3, H, W] -> [B, N, D], resized to the 256-px build size first as JEPA-WM does
        (bilinear; after the per-channel normalisation, which commutes with it up to float
        rounding), each frame a tubelet of itself, `normalize_reps` where configured."""
        size = self.config.input_size
        if images.shape[-2:] != (size, size):
            images = F.interpolate(images, size=(size, size), mode="bilinear", align_corners=False)
        return encode_frames(self, images)

    def forward(self, video: torch.Tensor) -> torch.Tensor:
        """Normalised clips [B, 3, T, H, W] -> tokens [B, (T/2)(H/16)(W/16), D]."""
        _, _, frames, height, width = video.shape
        tokens = self.patch_embed(video)
        tables = None
        if self.config.version == 1:
            tokens = tokens + self.position_table(frames, height, width)
        else:
            tables = self.rope(frames, height, width, tokens.dtype)
        for block in self.blocks:
            tokens = block(tokens, tables)
        return self.norm(tokens)


def preprocess(frames: torch.Tensor, size: int) -> torch.Tensor:
    """uint8 frames [B, 3, H, W] -> JEPA-WM's encoder input: /255, bilinear resize to `size`
    (align_corners False, no antialias; an identity at `size`), ImageNet mean/std."""
    x = frames.float() / 255.0
    if x.shape[-2:] != (size, size):
        x = F.interpolate(x, size=(size, size), mode="bilinear", align_corners=False)
    mean = torch.tensor(IMAGENET_MEAN)[None, :, None, None]
    std = torch.tensor(IMAGENET_STD)[None, :, None, None]
    return (x - mean) / std


def frame_tokens(encoder: VJepaEncoder, images: torch.Tensor) -> torch.Tensor:
    """Normalised images [B, 3, H, W], each encoded on its own as a two-frame tubelet of itself
    -> the encoder's patch tokens [B, (H/16)(W/16), D]."""
    return encoder(images[:, :, None].expand(-1, -1, TUBELET, -1, -1))


def encode_frames(encoder: VJepaEncoder, images: torch.Tensor) -> torch.Tensor:
    """What the world model receives: `frame_tokens`, with JEPA-WM's `normalize_reps` (an
    affine-free LayerNorm over D, eps 1e-5, on top of the encoder's own) where the config asks
    (every ViT-g config)."""
    tokens = frame_tokens(encoder, images)
    if encoder.config.normalize_reps:
        tokens = F.layer_norm(tokens, tokens.shape[-1:], eps=1e-5)
    return tokens


def load_released(path: str | Path, config: VJepaConfig) -> VJepaEncoder:
    """A released V-JEPA encoder file (V-JEPA 1 `vitl16.pth.tar`, V-JEPA 2 `vitl.pt`,
    `vitg.pt`): the `encoder` entry, `module.backbone.` / `module.` prefixes stripped, every
    key and shape checked against `config` (errors name them). V-JEPA 2 files may carry a
    `pos_embed` that the RoPE model has no place for; JEPA-WM drops it (strict=False), and so
    do we, by name - nothing else is let through."""
    ckpt = load_file(path)
    if not isinstance(ckpt, dict) or "encoder" not in ckpt:
        found = sorted(ckpt) if isinstance(ckpt, dict) else type(ckpt).__name__
        raise CheckpointError(
            f"{path}: expected a V-JEPA release (a dict with key 'encoder'), got {found}"
        )
    state = {
        k.removeprefix("module.").removeprefix("backbone."): v for k, v in ckpt["encoder"].items()
    }
    if config.version == 2:
        state.pop("pos_embed", None)
    model = VJepaEncoder(config)
    load_into(model, state, f"{path} ['encoder']")
    return model.eval()
