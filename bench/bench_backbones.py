"""The official V-JEPA backbones' CPU cost: frames encoded per second (256 px, each frame a
tubelet of itself) and candidate unrolls per second of the DINO-WM predictor at the backbone's
width (the released MetaWorld V-JEPA world-model configs: pred_embed_dim = encoder width,
depth 6, 16 x 16 tokens, 3 context frames, 6 steps), each against its compute bound (FLOPs at
the measured dense-matmul rate). Full-size models with default init: the cost does not depend
on the weights. What a candidate costs in the audit: its unroll, plus its share of the
encoded context and goal frames (one anchor's frames serve all of its candidates).
"""

from __future__ import annotations

import torch
from torch.utils.flop_counter import FlopCounterMode

from arcbench.models.predictor_dinowm import DinoWMConfig, DinoWMPredictor
from arcbench.models.rollout import unroll
from arcbench.models.vjepa import VARIANTS, VJepaEncoder
from arcbench.runtime import configure_torch
from bench.bench_scoring import _peak_flops, _sdpa_flops
from bench.timing import best_rate

FRAMES, CANDIDATES = 2, 4


def _flops(work) -> float:
    cpu_sdpa = torch.ops.aten._scaled_dot_product_flash_attention_for_cpu
    counter = FlopCounterMode(display=False, custom_mapping={cpu_sdpa: _sdpa_flops})
    with torch.inference_mode(), counter:
        work()
    return counter.get_total_flops()


def _encoder_row(name: str, peak: float) -> tuple[str, str, float, float, str]:
    torch.manual_seed(0)
    encoder = VJepaEncoder(VARIANTS[name]).eval()
    images = torch.randn(FRAMES, 3, 256, 256)
    with torch.inference_mode():
        per_frame = _flops(lambda: encoder.patch_tokens(images)) / FRAMES
        rate = best_rate(FRAMES, lambda: encoder.patch_tokens(images))
    note = f"vs compute bound ({per_frame / 1e9:.0f} GFLOP a frame)"
    return f"{name} encode", "frames/s", rate, peak / per_frame, note


def _predictor_row(name: str, peak: float) -> tuple[str, str, float, float, str]:
    torch.manual_seed(0)
    width = VARIANTS[name].embed_dim
    config = DinoWMConfig(enc_dim=width, dim_head=64, num_heads=16, mlp_dim=2048)
    predictor = DinoWMPredictor(config).eval()
    visual = torch.randn(1, config.patches, width)
    proprio = torch.randn(1, config.patches, config.proprio_emb_dim)
    actions = torch.randn(6, CANDIDATES, config.action_dim)
    with torch.inference_mode():
        per_candidate = _flops(lambda: unroll(predictor, visual, proprio, actions)) / CANDIDATES
        rate = best_rate(CANDIDATES, lambda: unroll(predictor, visual, proprio, actions))
    note = f"vs compute bound ({per_candidate / 1e9:.0f} GFLOP a candidate)"
    return f"{name} predictor unroll", "candidates/s", rate, peak / per_candidate, note


def run() -> list[tuple[str, str, float, float, str]]:
    configure_torch(torch.get_num_threads())
    peak = _peak_flops()
    return [row(name, peak) for name in VARIANTS for row in (_encoder_row, _predictor_row)]
