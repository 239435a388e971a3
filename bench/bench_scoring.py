"""Scoring throughput (candidates/s) of the batched scorer against the raw batched predictor
unroll of the same model on the same batch, and its speed-up over scoring one candidate at a
time. The model has the default local dims (config.yaml) with random weights: speed does not
depend on what the weights are."""

from __future__ import annotations

import io
import time

import pyarrow.parquet as pq
import torch

from arcbench import scorers
from arcbench.candidates import PoolSpec, make_pool
from arcbench.config import load_yaml
from arcbench.envs.pusht import PushTEnv
from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig
from arcbench.models.predictor_adaln import AdaLNConfig, AdaLNPredictor, ProprioEncoder
from arcbench.models.rollout import unroll
from arcbench.models.world_model import WorldModel
from arcbench.runtime import configure_torch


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

    start = time.perf_counter()
    scorers.score_with_model(model, env, anchors, cands, scorer, batch=batch)
    ours = n / (time.perf_counter() - start)

    tokens = model.tokens
    with torch.inference_mode():
        v = torch.randn(n, tokens, model.predictor.config.enc_dim)
        p = torch.randn(n, tokens, model.predictor.config.proprio_emb_dim)
        a = torch.randn(6, n, 10)
        start = time.perf_counter()
        for lo in range(0, n, batch):
            unroll(model.predictor, v[lo : lo + batch], p[lo : lo + batch], a[:, lo : lo + batch])
        raw = n / (time.perf_counter() - start)

    few = cands.slice(0, 32)
    start = time.perf_counter()
    scorers.score_with_model(model, env, anchors, few, scorer, batch=1)
    unroll_single = few.num_rows / (time.perf_counter() - start)

    # The loop a script without batching or caching runs: per candidate, render and encode its
    # anchor's context and goal, then unroll that one candidate.
    ids = anchors.column("anchor_id").to_pylist()
    start = time.perf_counter()
    for i in range(few.num_rows):
        row = ids.index(few.column("anchor_id")[i].as_py())
        scorers.score_with_model(
            model, env, anchors.slice(row, 1), few.slice(i, 1), scorer, batch=1
        )
    naive = few.num_rows / (time.perf_counter() - start)
    return [
        (
            "scoring (batched)",
            "candidates/s",
            ours,
            raw,
            "vs raw batched predictor unroll (goal >= 0.9)",
        ),
        (
            "speed-up over a one-candidate loop",
            "x",
            ours / naive,
            20.0,
            "ratio = speed-up / 20 (goal >= 1)",
        ),
        (
            "speed-up over unrolling one at a time",
            "x",
            ours / unroll_single,
            1.0,
            "observations already cached",
        ),
    ]
