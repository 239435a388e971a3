"""Training throughput (optimiser steps/s) of the stand-in's two training loops against the
compute bound of this machine: the step's FLOPs (forward and backward, counted with
`FlopCounterMode`, attention included) at the measured dense-matmul rate. The ratio is the
fraction of the machine's matmul rate a step reaches; what is left is the elementwise work
(GELU, norms, AdamW), attention at the models' small head widths and the framework's dispatch.

Shapes are the default config's (config.yaml): the encoder's masked-latent step at its batch, and
the predictor's step at MetaWorld's dims (its longest job), on one thread, as the
`train` rules run. Random data: speed does not depend on the values.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch
from torch.utils.flop_counter import FlopCounterMode

from arcbench.infra.config import load_yaml, per_env
from arcbench.models.dinov2 import ViTConfig
from arcbench.models.official import FRAMESKIP, OFFICIAL_DIMS
from arcbench.models.predictor_adaln import AdaLNConfig, AdaLNPredictor, ProprioEncoder
from arcbench.models.train import pretrain_encoder, train_predictor
from arcbench.runtime import configure_torch
from bench.bench_scoring import SECONDS, _peak_flops, _sdpa_flops
from bench.timing import best_rates, rate_of

STEPS = 4  # optimiser steps per timed call


def _flops(work: Callable[[], object]) -> float:
    """FLOPs of one call of `work` (CPU's fused attention mapped onto its standard formula)."""
    cpu_sdpa = torch.ops.aten._scaled_dot_product_flash_attention_for_cpu
    cpu_sdpa_bwd = torch.ops.aten._scaled_dot_product_flash_attention_for_cpu_backward
    mapping = {cpu_sdpa: _sdpa_flops, cpu_sdpa_bwd: _sdpa_backward_flops}
    counter = FlopCounterMode(display=False, custom_mapping=mapping)
    with counter:
        work()
    return counter.get_total_flops()


def _sdpa_backward_flops(grad_out_shape, query_shape, key_shape, value_shape, *args, **kwargs):
    """Attention's backward: twice its forward's matmuls (dQ, dK from dS; dV, dS from dO)."""
    return 2 * _sdpa_flops(query_shape, key_shape, value_shape)


def _encoder(config: dict) -> Callable[[], object]:
    lm = config["local_models"]
    vit = ViTConfig(**lm["encoder"], img_size=config["envs"]["image_size"])
    size = config["envs"]["image_size"]
    images = np.random.default_rng(0).integers(0, 256, (512, size, size, 3), dtype=np.uint8)
    return lambda: pretrain_encoder(images, vit, STEPS, lm["encoder_batch"], lm["encoder_lr"], 0)


def _predictor(config: dict) -> Callable[[], object]:
    """STEPS optimiser steps of MetaWorld's predictor: one epoch of exactly STEPS batches."""
    lm, enc = config["local_models"], config["local_models"]["encoder"]
    action, proprio = OFFICIAL_DIMS["metaworld"]
    grid = config["envs"]["image_size"] // enc["patch_size"]
    arch = AdaLNConfig(
        enc_dim=enc["embed_dim"], action_dim=FRAMESKIP * action, proprio_dim=proprio,
        grid=(grid, grid), **lm["predictor"],
    )  # fmt: skip
    span = lm["hist"] + lm["rollout_steps"] - 1
    trajectories, frames = STEPS * lm["predictor_batch"], span + 1  # one window per trajectory
    rng = np.random.default_rng(0)
    latents = rng.standard_normal((trajectories, frames, grid * grid, enc["embed_dim"]))
    prop = rng.standard_normal((trajectories, frames, proprio))
    actions = rng.standard_normal((trajectories, frames - 1, FRAMESKIP * action))
    latents, prop, actions = (x.astype(np.float32) for x in (latents, prop, actions))

    lr = per_env(lm["predictor_lr"], "metaworld")

    def steps() -> object:
        return train_predictor(
            latents, prop, actions,
            AdaLNPredictor(arch), ProprioEncoder(proprio, arch.proprio_emb_dim),
            1, lm["predictor_batch"], lr, 0, lm["hist"], lm["rollout_steps"],
        )  # fmt: skip

    return steps


def run() -> list[tuple[str, str, float, float, str]]:
    configure_torch(1)  # the train rules' thread count (config threads.train)
    config = load_yaml("config.yaml")
    peak = _peak_flops()
    rows = []
    for name, work in (
        ("encoder", _encoder(config)),
        ("predictor (MetaWorld)", _predictor(config)),
    ):
        flops = _flops(work) / STEPS
        (ours,) = best_rates([rate_of(STEPS, work)], SECONDS)
        rows.append(
            (
                f"training step: {name} vs compute bound",
                "steps/s",
                ours,
                peak / flops,
                f"{flops / 1e9:.2f} GFLOP/step at {peak / 1e9:.0f} GFLOP/s (1 thread)",
            )
        )
    return rows
