"""Planner benchmark: candidate unrolls per second inside the CEM planner against the raw
predictor unroll of the same samples (no rendering, no objective, no CEM bookkeeping), both
measured here and now on the local Push-T-sized model. The ratio's goal is >= 0.9; the
planner's overhead (everything but the unroll, within a plan) is printed against its 5% goal.
"""

from __future__ import annotations

import time

import numpy as np
import torch

from arcbench.envs.pusht import PushTEnv
from arcbench.models.rollout import unroll
from arcbench.planning.cem import CEMConfig, plan
from arcbench.planning.episodes import LatentCost
from arcbench.runtime import configure_torch
from bench.bench_scoring import SECONDS, _model
from bench.timing import best_rates, rate_of

CONFIG = CEMConfig(iterations=5, samples=64, elites=8, horizon=6)  # the paper's masking budget


def run() -> list[tuple[str, str, float, float, str]]:
    configure_torch(torch.get_num_threads())
    from arcbench.infra.config import load_yaml

    model, env = _model(load_yaml("config.yaml")), PushTEnv()
    anchor = env.sample_anchor(np.random.default_rng(0), "test")
    cost = LatentCost(model, env, anchor.goal, "official_l2")
    cost.observe(np.asarray(anchor.start))
    unrolls = CONFIG.iterations * CONFIG.samples
    action_dim = env.action_dim * env.frameskip

    def one_plan() -> None:
        plan(cost, CONFIG.horizon, action_dim, CONFIG, torch.Generator().manual_seed(0), 1)

    actions = torch.randn(CONFIG.horizon, CONFIG.samples, action_dim)
    v = cost.ctx_v.expand(CONFIG.samples, -1, -1)
    p = cost.ctx_p.expand(CONFIG.samples, -1, -1)

    @torch.inference_mode()
    def raw_unrolls() -> None:
        for _ in range(CONFIG.iterations):
            unroll(model.predictor, v, p, actions, model.ctxt_window)

    ours, raw = best_rates([rate_of(unrolls, one_plan), rate_of(unrolls, raw_unrolls)], SECONDS)
    overhead = 1.0 - ours / raw
    start = time.perf_counter()
    one_plan()
    per_plan = time.perf_counter() - start
    return [
        *batching_rows(),
        ("planner (CEM) unrolls", "unrolls/s", ours, raw, "vs raw predictor unroll"),
        (
            "planner overhead within a plan",
            "%",
            100 * max(overhead, 0.0),
            5.0,
            f"goal <= 5%; one plan {per_plan:.2f} s ({unrolls} unrolls)",
        ),
    ]


def batching_rows() -> list[tuple[str, str, float, float, str]]:
    """Whether unrolling several episodes' samples in one call is faster: unrolls/s of one
    episode's 64 samples per call against three episodes' 192 in one call."""
    from arcbench.infra.config import load_yaml

    model = _model(load_yaml("config.yaml"))
    c = model.predictor.config
    timers = []
    for n in (CONFIG.samples, 3 * CONFIG.samples):
        v = torch.randn(n, model.tokens, c.enc_dim)
        p = torch.randn(n, model.tokens, c.proprio_emb_dim)
        a = torch.randn(CONFIG.horizon, n, c.action_dim)

        @torch.inference_mode()
        def call(v=v, p=p, a=a) -> None:
            unroll(model.predictor, v, p, a, model.ctxt_window)

        timers.append(rate_of(n, call))
    one, three = best_rates(timers, SECONDS)
    return [
        (
            "3 episodes' samples in one unroll",
            "unrolls/s",
            three,
            one,
            "vs one episode's 64 per call (ratio > 1: batching episodes pays)",
        )
    ]
