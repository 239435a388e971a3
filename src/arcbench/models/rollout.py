"""The reference unroll: a one-frame context rolled forward through a candidate's actions.

For step h = 0..H-1 the predictor sees the last <= `ctxt_window` frames, the matching last
actions (frame i always paired with action i) and the last proprio features, with positions
re-based to 0 at every call; only the last output frame is kept and appended. The result is
time-first, index 0 being the context itself.
"""

from __future__ import annotations

import torch
from torch import nn


def unroll(
    predictor: nn.Module,
    visual: torch.Tensor,
    proprio: torch.Tensor,
    actions: torch.Tensor,
    ctxt_window: int = 2,
) -> tuple[torch.Tensor, torch.Tensor]:
    """visual [B or 1, N, E] and proprio features [B or 1, N, P] of the context frame;
    actions [H, B, A] normalised model actions -> (visual [H + 1, B, N, E], proprio [H + 1, B, N, P])."""
    horizon, batch, _ = actions.shape
    frames_v = [visual.expand(batch, *visual.shape[1:])]
    frames_p = [proprio.expand(batch, *proprio.shape[1:])]
    for h in range(horizon):
        lo = max(0, h + 1 - ctxt_window)
        v = torch.stack(frames_v[lo : h + 1], dim=1)
        p = torch.stack(frames_p[lo : h + 1], dim=1)
        a = actions[lo : h + 1].transpose(0, 1)
        out_v, out_p = predictor(v, a, p, last_only=True)
        frames_v.append(out_v[:, 0])
        frames_p.append(out_p[:, 0])
    return torch.stack(frames_v), torch.stack(frames_p)
