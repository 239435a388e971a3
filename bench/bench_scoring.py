"""Scoring throughput (candidates/s) of the batched scorer against the raw batched predictor
unroll of the same model on the same batch; its speed-up over scoring one candidate at a time,
against the compute bound of this machine.

The compute bound: no scorer can unroll a candidate faster than its FLOPs (counted with
`FlopCounterMode`, attention included) at this machine's measured dense-matmul rate, so a
one-candidate loop can be beaten by at most (its time per candidate) / (FLOPs / peak). On a
machine where that bound is below the issue's 20x goal, the goal is out of reach for any
implementation of the released computation there; the row says so instead of hiding it.

The model has the default local dims (config.yaml) with random weights: speed does not depend on
what the weights are. Every path is warmed up once and timed best-of-several, the scorer and its
raw limit in turn (bench.timing), because this 2-core machine drifts by tens of percent within
seconds.
"""

from __future__ import annotations

import io
from collections.abc import Callable

import pyarrow.parquet as pq
import torch
from torch.utils.flop_counter import FlopCounterMode, sdpa_flop_count

from arcbench.envs.pusht import PushTEnv
from arcbench.infra.config import load_yaml
from arcbench.models import scorers
from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig
from arcbench.models.predictor_adaln import AdaLNConfig, AdaLNPredictor, ProprioEncoder
from arcbench.models.rollout import unroll
from arcbench.models.world_model import WorldModel
from arcbench.pools.candidates import PoolSpec, make_pool
from arcbench.runtime import configure_torch
from bench.timing import best_rate, best_rates, rate_of

GOAL = 20.0
SECONDS = 8.0  # each compared pair is timed in turn for this long (bench.timing)


def _peak_flops() -> float:
    """FLOP/s of a large float32 matmul: the dense compute rate of this machine."""
    x = torch.randn(2048, 2048)
    return best_rate(2 * 2048**3, lambda: x @ x)


def _sdpa_flops(query_shape, key_shape, value_shape, *args, out_shape=None, **kwargs) -> int:
    """QK^T and AV of one attention call (the softmax is not counted, as for matmuls' adds)."""
    return sdpa_flop_count(query_shape, key_shape, value_shape)


def _flops_per_candidate(model: WorldModel, batch: int) -> float:
    """FLOPs of one candidate's unroll, attention included (CPU's fused attention kernel is not
    in FlopCounterMode's table, so its standard formula is mapped onto it)."""
    c = model.predictor.config
    v = torch.randn(batch, model.tokens, c.enc_dim)
    p = torch.randn(batch, model.tokens, c.proprio_emb_dim)
    a = torch.randn(6, batch, c.action_dim)
    cpu_sdpa = torch.ops.aten._scaled_dot_product_flash_attention_for_cpu
    counter = FlopCounterMode(display=False, custom_mapping={cpu_sdpa: _sdpa_flops})
    with torch.inference_mode(), counter:
        unroll(model.predictor, v, p, a)
    return counter.get_total_flops() / batch


def _model(config: dict) -> WorldModel:
    torch.manual_seed(0)
    size = config["envs"]["image_size"]
    enc_cfg = ViTConfig(img_size=size, **config["local_models"]["encoder"])
    grid = size // enc_cfg.patch_size
    pred_cfg = AdaLNConfig(
        enc_dim=enc_cfg.embed_dim,
        action_dim=10,
        proprio_dim=4,
        grid=(grid, grid),
        **config["local_models"]["predictor"],
    )
    stats = {
        "action_mean": [0.0] * 10,
        "action_std": [0.2] * 10,
        "proprio_mean": [256.0] * 2 + [0.0] * 2,
        "proprio_std": [100.0] * 4,
    }
    return WorldModel(
        DinoVisionTransformer(enc_cfg),
        AdaLNPredictor(pred_cfg),
        ProprioEncoder(4, pred_cfg.proprio_emb_dim),
        stats,
        size,
    )


def _raw_unroll(model: WorldModel, n: int, batch: int) -> Callable[[], None]:
    """The raw limit: the predictor unrolled over random latents in the scoring batch size,
    with no rendering, encoding or objective."""
    c = model.predictor.config
    v = torch.randn(n, model.tokens, c.enc_dim)
    p = torch.randn(n, model.tokens, c.proprio_emb_dim)
    a = torch.randn(6, n, c.action_dim)

    @torch.inference_mode()
    def raw_unroll() -> None:
        for lo in range(0, n, batch):
            unroll(model.predictor, v[lo : lo + batch], p[lo : lo + batch], a[:, lo : lo + batch])

    return raw_unroll


def _rows(
    ours: float, raw: float, bound: float, naive: float, unroll_single: float, reach: str
) -> list[tuple[str, str, float, float, str]]:
    """The printed rows: each measured rate beside the limit it is compared with."""
    return [
        (
            "scoring (batched)",
            "candidates/s",
            ours,
            raw,
            "vs raw batched predictor unroll",
        ),
        (
            "scoring (batched) vs compute bound",
            "candidates/s",
            ours,
            bound,
            "vs (measured matmul FLOP/s) / (FLOPs per candidate)",
        ),
        (
            "speed-up over a one-candidate loop",
            "x",
            ours / naive,
            bound / naive,
            f"vs the compute bound; goal {GOAL:.0f}x is {reach} the bound on this machine",
        ),
        (
            "speed-up over unrolling one at a time",
            "x",
            ours / unroll_single,
            1.0,
            "observations already cached",
        ),
    ]


def run() -> list[tuple[str, str, float, float, str]]:
    configure_torch(torch.get_num_threads())
    config = load_yaml("config.yaml")
    model, env = _model(config), PushTEnv()
    families = tuple(config["envs"]["families"]["pusht"].items())
    anchors, cands = (
        pq.read_table(io.BytesIO(b))
        for b in make_pool(PoolSpec("pusht", "test", (0,), 16, families, 30), 0, {})
    )
    scorer = [scorers.get("official_l2")]
    batch = config["scoring"]["batch"]
    n = cands.num_rows

    ours, raw = best_rates(
        [
            rate_of(
                n, lambda: scorers.score_with_model(model, env, anchors, cands, scorer, batch=batch)
            ),
            rate_of(n, _raw_unroll(model, n, batch)),
        ],
        SECONDS,
    )

    few = cands.slice(0, 32)
    unroll_single = best_rate(
        few.num_rows, lambda: scorers.score_with_model(model, env, anchors, few, scorer, batch=1)
    )

    # The loop a script without batching or caching runs: per candidate, render and encode its
    # anchor's context and goal, then unroll that one candidate.
    ids = anchors.column("anchor_id").to_pylist()
    rows = [ids.index(a) for a in few.column("anchor_id").to_pylist()]

    def one_at_a_time() -> None:
        for i, row in enumerate(rows):
            scorers.score_with_model(
                model, env, anchors.slice(row, 1), few.slice(i, 1), scorer, batch=1
            )

    naive = best_rate(few.num_rows, one_at_a_time)
    bound = _peak_flops() / _flops_per_candidate(model, batch)
    reach = "within" if naive * GOAL <= bound else "beyond"
    return _rows(ours, raw, bound, naive, unroll_single, reach)
