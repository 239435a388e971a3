"""The end-to-end JEPA's plan cost: one CEM plan at the masking budget (5 x 64 x 8, horizon 6)
with the `lewm` model at its configured size against the same plan with the JEPA-WM-layout
stand-in, both built here at their configured sizes for Push-T's dims and timed in turn. The
ratio is how many times cheaper a lewm plan is (goal: at least 10)."""

from __future__ import annotations

import numpy as np
import torch

from arcbench.envs.pusht import PushTEnv
from arcbench.models.lewm import Encoder, LeWMConfig, LeWorldModel, Predictor, Projector
from arcbench.planning.cem import CEMConfig, plan
from arcbench.planning.episodes import LatentCost
from arcbench.runtime import configure_torch
from bench.bench_scoring import SECONDS, _model
from bench.timing import best_rates, rate_of

CONFIG = CEMConfig(iterations=5, samples=64, elites=8, horizon=6)  # the masking budget


def _lewm(config: dict, stats: dict) -> LeWorldModel:
    torch.manual_seed(0)
    dims = LeWMConfig(
        image_size=config["envs"]["image_size"], action_dim=10, proprio_dim=4,
        **{**config["lewm"]["arch"], "channels": tuple(config["lewm"]["arch"]["channels"])},
    )  # fmt: skip
    return LeWorldModel(dims, Encoder(dims), Projector(dims), Predictor(dims), stats)


def run() -> list[tuple[str, str, float, float, str]]:
    configure_torch(torch.get_num_threads())
    from arcbench.infra.config import load_yaml

    config = load_yaml("config.yaml")
    stand_in, env = _model(config), PushTEnv()
    lewm = _lewm(config, stand_in.stats)
    anchor = env.sample_anchor(np.random.default_rng(0), "test")
    action_dim = env.action_dim * env.frameskip

    def planner(model: object) -> object:
        cost = LatentCost(model, env, anchor.goal, "official_l2")
        cost.observe(np.asarray(anchor.start))

        def one_plan() -> None:
            plan(cost, CONFIG.horizon, action_dim, CONFIG, torch.Generator().manual_seed(0), 1)

        return rate_of(1, one_plan)

    ours, stand = best_rates([planner(lewm), planner(stand_in)], SECONDS)
    return [
        (
            "lewm plan vs stand-in plan",
            "plans/s",
            ours,
            stand,
            "ratio = times cheaper than the stand-in's plan (goal >= 10)",
        )
    ]
