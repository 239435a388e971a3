"""The DINO-WM predictor (`ViTPredictor`), the second predictor family, in its released layout.

Tokens are per patch `[visual | proprio embedding | action embedding]` on the channel axis (the
action embedding is a Conv1d over the 5 concatenated env actions, tiled over the patches), with a
learned absolute position embedding over `num_frames * patches` positions sliced to the input.
A pre-LN transformer (attention without qkv bias, `dim_head` 64, GELU MLP) with a frame-causal
mask stored as the buffer `bias`, then a final LayerNorm and no output projection; the output is
split back by dropping the action channels and then the proprio channels.

Released keys: `pos_embedding`, `transformer.layers.i.0.{norm, to_qkv, to_out.0, bias}`,
`transformer.layers.i.1.net.{0, 1, 4}`, `transformer.norm`; the action and proprio encoders are
top-level entries of the checkpoint (`action_encoder`, `proprio_encoder`), each a Conv1d `patch_embed`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import torch
from torch import nn

from arcbench.models.predictor_adaln import frame_causal_mask


@dataclass(frozen=True)
class DinoWMConfig:
    enc_dim: int = 384
    proprio_emb_dim: int = 20
    action_emb_dim: int = 10
    action_dim: int = 10
    proprio_dim: int = 4
    depth: int = 6
    num_heads: int = 16
    dim_head: int = 64
    mlp_dim: int = 2048
    num_frames: int = 4
    grid: tuple[int, int] = (16, 16)

    @property
    def width(self) -> int:
        return self.enc_dim + self.proprio_emb_dim + self.action_emb_dim

    @property
    def patches(self) -> int:
        return self.grid[0] * self.grid[1]

    def as_dict(self) -> dict:
        d = asdict(self)
        d["grid"] = list(self.grid)
        return d


class Attention(nn.Module):
    def __init__(self, config: DinoWMConfig) -> None:
        super().__init__()
        inner = config.dim_head * config.num_heads
        self.heads = config.num_heads
        self.scale = config.dim_head**-0.5
        self.norm = nn.LayerNorm(config.width)
        self.to_qkv = nn.Linear(config.width, 3 * inner, bias=False)
        self.to_out = nn.Sequential(nn.Linear(inner, config.width))
        mask = frame_causal_mask(config.num_frames, config.patches).float()
        self.register_buffer("bias", mask[None, None])

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        b, n, _ = x.shape
        q, k, v = (
            t.reshape(b, n, self.heads, -1).transpose(1, 2)
            for t in self.to_qkv(self.norm(x)).chunk(3, dim=-1)
        )
        dots = (q @ k.transpose(-1, -2)) * self.scale
        dots = dots.masked_fill(self.bias[:, :, :n, :n] == 0, float("-inf"))
        out = dots.softmax(dim=-1) @ v
        return self.to_out(out.transpose(1, 2).reshape(b, n, -1))


class FeedForward(nn.Module):
    def __init__(self, config: DinoWMConfig) -> None:
        super().__init__()
        self.net = nn.Sequential(
            nn.LayerNorm(config.width),
            nn.Linear(config.width, config.mlp_dim),
            nn.GELU(),
            nn.Dropout(0.0),
            nn.Linear(config.mlp_dim, config.width),
            nn.Dropout(0.0),
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net(x)


class Transformer(nn.Module):
    def __init__(self, config: DinoWMConfig) -> None:
        super().__init__()
        self.layers = nn.ModuleList(
            nn.ModuleList([Attention(config), FeedForward(config)]) for _ in range(config.depth)
        )
        self.norm = nn.LayerNorm(config.width)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        for attn, ff in self.layers:
            x = attn(x) + x
            x = ff(x) + x
        return self.norm(x)


class ViTPredictor(nn.Module):
    """The released `predictor` state dict."""

    def __init__(self, config: DinoWMConfig) -> None:
        super().__init__()
        self.pos_embedding = nn.Parameter(
            torch.zeros(1, config.num_frames * config.patches, config.width)
        )
        self.transformer = Transformer(config)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.transformer(x + self.pos_embedding[:, : x.shape[1]])


class Conv1dEmbedding(nn.Module):
    """DINO-WM's action/proprio encoder: Conv1d(k=1) `patch_embed`, one vector per frame."""

    def __init__(self, in_dim: int, emb_dim: int) -> None:
        super().__init__()
        self.patch_embed = nn.Conv1d(in_dim, emb_dim, kernel_size=1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """[B, T, in] -> [B, T, emb]."""
        b, t, d = x.shape
        return self.patch_embed(x.reshape(b * t, d, 1)).reshape(b, t, -1)


class DinoWMPredictor(nn.Module):
    """The predictor with its action encoder, behind the same call as `AdaLNPredictor`."""

    def __init__(self, config: DinoWMConfig) -> None:
        super().__init__()
        self.config = config
        self.predictor = ViTPredictor(config)
        self.action_encoder = Conv1dEmbedding(config.action_dim, config.action_emb_dim)

    def forward(
        self,
        visual: torch.Tensor,
        actions: torch.Tensor,
        proprio: torch.Tensor,
        last_only: bool = False,
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """visual [B, T, N, E], actions [B, T, A], proprio features [B, T, N, P] ->
        (visual [B, T, N, E], proprio features [B, T, N, P]), frame t predicting t + 1;
        `last_only` keeps the last frame's prediction only (T = 1), the call of `AdaLNPredictor`."""
        b, t, n, _ = visual.shape
        act = self.action_encoder(actions)[:, :, None].expand(b, t, n, -1)
        x = torch.cat([visual, proprio, act], dim=-1).reshape(b, t * n, -1)
        out = self.predictor(x).reshape(b, t, n, -1)
        if last_only:
            out = out[:, -1:]
        c = self.config
        return out[..., : c.enc_dim], out[..., c.enc_dim : c.enc_dim + c.proprio_emb_dim]
