"""The JEPA-WM AdaLN predictor and proprio encoder, in the released key layout.

Tokens: the visual tokens of each frame go through `predictor_embed`, the per-patch proprio
feature is concatenated on the channel axis, and the sequence is flattened frame-major
(t * N + h * W + w). Actions never become tokens: `action_encoder` embeds each frame's action, and
every block turns it (SiLU, Linear) into shift/scale/gate for its attention and MLP branches,
shared by all tokens of that frame. Attention is block-causal by frame with 3-D RoPE; after the
blocks, `predictor_norm` normalises all channels jointly, the visual part goes through
`predictor_proj` and the proprio part is the predicted proprio feature. Output frame t predicts
frame t + 1.

The RoPE is the reference's, not a textbook one (see `rope_3d`).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import torch
import torch.nn.functional as F
from torch import nn

from arcbench.models.dinov2 import Mlp


@dataclass(frozen=True)
class AdaLNConfig:
    """Dimensions of an AdaLN predictor (defaults: the released Push-T JEPA-WM)."""

    enc_dim: int = 384  # visual token width of the encoder
    pred_dim: int = 384  # visual width inside the predictor
    proprio_emb_dim: int = 16
    action_dim: int = 10  # frameskip x env action dim
    proprio_dim: int = 4
    depth: int = 6
    num_heads: int = 16
    mlp_ratio: float = 4.0
    grid: tuple[int, int] = (16, 16)

    @property
    def width(self) -> int:
        return self.pred_dim + self.proprio_emb_dim

    def as_dict(self) -> dict:
        d = asdict(self)
        d["grid"] = list(self.grid)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> AdaLNConfig:
        return cls(**{**d, "grid": tuple(d["grid"])})


def rope_frequencies(dim: int) -> torch.Tensor:
    """The reference's per-axis table: omega_j = 10000^(-j / (dim/2)), tiled twice ([w, w])."""
    half = dim // 2
    omega = 10000.0 ** (-torch.arange(half, dtype=torch.float32) / half)
    return torch.cat([omega, omega])


def rope_tables(
    positions: torch.Tensor, head_dim: int, dtype: torch.dtype
) -> tuple[torch.Tensor, torch.Tensor]:
    """cos and signed sin [L, head_dim] used by `rope_3d`, built once per predictor call (every
    block and head shares them).

    The first 3 * d dims (d = head_dim // 3 rounded down to even) rotate by frame, row and
    column; the rest pass through (cos 1, sin 0). The partner of each element is the other of
    its pair (`pair_partner`).
    """
    d = (head_dim // 3) // 2 * 2
    freqs = rope_frequencies(d).to(positions.device)
    angle = torch.cat(
        [positions[:, axis, None].to(torch.float32) * freqs[None] for axis in range(3)], dim=1
    )
    cos = torch.ones(len(positions), head_dim, device=positions.device)
    sin = torch.zeros(len(positions), head_dim, device=positions.device)
    cos[:, : 3 * d], sin[:, : 3 * d] = angle.cos(), angle.sin()
    # partner[2j] = -x[2j+1], partner[2j+1] = x[2j]: the pairs swap, the sign is folded into sin
    sign = torch.ones(head_dim, device=positions.device)
    sign[0 : 3 * d : 2] = -1.0
    return cos.to(dtype), (sin * sign).to(dtype)


def pair_partner(x: torch.Tensor) -> torch.Tensor:
    """`x` with the two elements of every pair of its last dim swapped (x[2j+1], x[2j]).

    Two strided slices stacked, not an index gather: on the predictor's q/k ([32, 128, 2, 4,
    20]) the gather `x[..., perm]` took 6.0 ms and this 1.2 ms, about 12% of a score job. The
    pass-through dims are swapped too; their sin is 0, so they add nothing (an odd last dim,
    as the official predictor's 25, is its own partner).
    """
    if x.shape[-1] % 2:
        return torch.cat((pair_partner(x[..., :-1]), x[..., -1:]), dim=-1)
    return torch.stack((x[..., 1::2], x[..., 0::2]), dim=-1).flatten(-2)


def rope_3d(
    x: torch.Tensor,
    positions: torch.Tensor,
    tables: tuple[torch.Tensor, torch.Tensor] | None = None,
) -> torch.Tensor:
    """The reference's 3-D RoPE on `x` [B, H, L, head_dim]; `positions` [L, 3] integer
    (frame, row, col), frames counted from the start of the window.

    Within each axis chunk of d dims, element e uses frequency omega[e mod d/2] (the table is
    tiled, not repeated per pair) and its interleaved partner (-x[2j+1] for 2j, x[2j] for
    2j+1): out = x cos + partner sin. A textbook RoPE does not match.
    """
    cos, sin = tables if tables is not None else rope_tables(positions, x.shape[-1], x.dtype)
    return x * cos + pair_partner(x) * sin


def token_positions(
    frames: int, grid: tuple[int, int], device: torch.device | None = None
) -> torch.Tensor:
    """(frame, row, col) of every token of a frame-major sequence, [frames * rows * cols, 3]."""
    t, h, w = torch.meshgrid(
        torch.arange(frames), torch.arange(grid[0]), torch.arange(grid[1]), indexing="ij"
    )
    return torch.stack([t, h, w], dim=-1).reshape(-1, 3).to(device)


def frame_causal_mask(
    frames: int, tokens_per_frame: int, device: torch.device | None = None
) -> torch.Tensor:
    """bool [L, L], True = may attend: a token of frame t sees every token of frames 0..t."""
    frame = torch.arange(frames, device=device).repeat_interleave(tokens_per_frame)
    return frame[:, None] >= frame[None, :]


class RoPEAttention(nn.Module):
    def __init__(self, dim: int, heads: int) -> None:
        super().__init__()
        self.heads = heads
        self.qkv = nn.Linear(dim, 3 * dim, bias=True)
        self.proj = nn.Linear(dim, dim)

    def forward(
        self,
        x: torch.Tensor,
        frames: int,
        rope: tuple[torch.Tensor, torch.Tensor],
        last_only: bool = False,
    ) -> torch.Tensor:
        """x [B, T*N, C] -> [B, T*N, C] (or the last frame's N rows with `last_only`).

        The block-causal mask is applied as one mask-free attention call per query frame over
        the keys of frames 0..t: the same result as the masked call, without computing the
        masked-out blocks. RoPE is applied before the head transpose, on contiguous memory
        (gathering the partners of a transposed q/k is several times slower)."""
        b, n, c = x.shape
        qkv = self.qkv(x).reshape(b, n, 3, self.heads, c // self.heads)
        cos, sin = rope
        qk = rope_3d(qkv[:, :, :2], None, (cos[:, None, None], sin[:, None, None]))
        q, k = qk.permute(2, 0, 3, 1, 4)
        v = qkv[:, :, 2].transpose(1, 2)
        per_frame = n // frames
        queries = [frames - 1] if last_only else range(frames)
        out = torch.cat(
            [
                F.scaled_dot_product_attention(
                    q[:, :, t * per_frame : (t + 1) * per_frame],
                    k[:, :, : (t + 1) * per_frame],
                    v[:, :, : (t + 1) * per_frame],
                )
                for t in queries
            ],
            dim=2,
        )
        return self.proj(out.transpose(1, 2).reshape(b, -1, c))


class AdaLNBlock(nn.Module):
    def __init__(self, dim: int, heads: int, mlp_ratio: float) -> None:
        super().__init__()
        self.norm1 = nn.LayerNorm(dim, eps=1e-6)
        self.attn = RoPEAttention(dim, heads)
        self.norm2 = nn.LayerNorm(dim, eps=1e-6)
        self.mlp = Mlp(dim, int(dim * mlp_ratio))
        self.adaLN_modulation = nn.Sequential(nn.SiLU(), nn.Linear(dim, 6 * dim))

    def forward(
        self,
        x: torch.Tensor,
        cond: torch.Tensor,
        rope: tuple[torch.Tensor, torch.Tensor],
        last_only: bool = False,
    ) -> torch.Tensor:
        """x [B, T*N, D]; cond [B, T, D] (the embedded action of each frame), broadcast over the
        frame's N tokens without materialising the repeat. With `last_only` only the last
        frame's rows are returned, [B, N, D]: every frame still feeds the attention keys, but
        the residual and MLP of the frames whose output is discarded are never computed."""
        b, t = cond.shape[:2]
        mod = self.adaLN_modulation(cond)[:, :, None]
        shift_msa, scale_msa, gate_msa, shift_mlp, scale_mlp, gate_mlp = mod.chunk(6, dim=-1)
        frames = x.reshape(b, t, -1, x.shape[-1])
        h = (self.norm1(frames) * (1 + scale_msa) + shift_msa).reshape(x.shape)
        attn = self.attn(h, t, rope, last_only)
        if last_only:
            frames, gate_msa = frames[:, -1:], gate_msa[:, -1:]
            shift_mlp, scale_mlp, gate_mlp = shift_mlp[:, -1:], scale_mlp[:, -1:], gate_mlp[:, -1:]
        frames = frames + gate_msa * attn.reshape(frames.shape)
        frames = frames + gate_mlp * self.mlp(self.norm2(frames) * (1 + scale_mlp) + shift_mlp)
        return frames.reshape(b, -1, x.shape[-1])


class AdaLNPredictor(nn.Module):
    """`VisionTransformerAdaLN` of JEPA-WM (action encoder inside, proprio as a feature)."""

    def __init__(self, config: AdaLNConfig) -> None:
        super().__init__()
        self.config = config
        width = config.width
        self.predictor_embed = nn.Linear(config.enc_dim, config.pred_dim)
        self.action_encoder = nn.Linear(config.action_dim, width)
        self.predictor_blocks = nn.ModuleList(
            AdaLNBlock(width, config.num_heads, config.mlp_ratio) for _ in range(config.depth)
        )
        self.predictor_norm = nn.LayerNorm(width, eps=1e-6)
        self.predictor_proj = nn.Linear(config.pred_dim, config.enc_dim)

    def forward(
        self,
        visual: torch.Tensor,
        actions: torch.Tensor,
        proprio: torch.Tensor,
        last_only: bool = False,
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """visual [B, T, N, enc_dim], actions [B, T, action_dim], proprio features [B, T, N, P]
        -> (visual [B, T, N, enc_dim], proprio features [B, T, N, P]), frame t predicting t + 1.
        `last_only` returns only the last frame's prediction (T = 1), which is all the unroll
        keeps: the last block then skips the discarded frames' residual, MLP and output."""
        b, t, n, _ = visual.shape
        x = torch.cat([self.predictor_embed(visual), proprio], dim=-1).reshape(b, t * n, -1)
        cond = self.action_encoder(actions)
        positions = token_positions(t, self.config.grid, x.device)
        rope = rope_tables(positions, self.config.width // self.config.num_heads, x.dtype)
        last = len(self.predictor_blocks) - 1
        for i, block in enumerate(self.predictor_blocks):
            x = block(x, cond, rope, last_only and i == last)
        x = self.predictor_norm(x).reshape(b, -1, n, x.shape[-1])
        pred = self.config.pred_dim
        return self.predictor_proj(x[..., :pred]), x[..., pred:]


class ProprioEncoder(nn.Module):
    """`ProprioceptiveEmbedding`: a Conv1d with kernel 1 from proprio dims to the feature width."""

    def __init__(self, proprio_dim: int, emb_dim: int) -> None:
        super().__init__()
        self.patch_embed = nn.Conv1d(proprio_dim, emb_dim, kernel_size=1)

    def forward(self, proprio: torch.Tensor, tokens: int) -> torch.Tensor:
        """Normalised proprio [B, T, p] -> per-patch features [B, T, tokens, emb_dim]."""
        b, t, p = proprio.shape
        feat = self.patch_embed(proprio.reshape(b * t, p, 1)).reshape(b, t, -1)
        return feat[:, :, None, :].expand(b, t, tokens, feat.shape[-1])
