"""Our CEM planner against a peer, stable-worldmodel's `CEMSolver` (stable-worldmodel 0.1.1),
in one process on the same costs, in plans per second. `make bench` runs it in .bench-venv
(environment.lock plus bench/peer-requirements.txt, CPU wheels only).

Two costs. A cheap analytic one (squared distance of every planned action to a fixed target;
horizon 5, 300 samples, 30 iterations, 30 elites: the peer's defaults), where the planners' own
bookkeeping is what differs: goal ours >= 2x its plans/s, printed beside the bound no planner
can beat (drawing the same noise and evaluating the same cost, nothing else). And the local
Push-T-sized world model's latent cost at the paper's masking budget, where the unroll
dominates: ~1x expected.

Why the peer's package is registered bare: `stable_worldmodel/__init__.py` imports its data and
env stack (torchvision, lancedb, ...), and the only torchvision wheels this machine's registries
hold are CUDA builds that do not load beside the CPU torch 2.13.0 ("operator torchvision::nms
does not exist"). Its solver modules import only torch, numpy, gymnasium and loguru, so the
package module is created without running its __init__ and `stable_worldmodel.solver.cem`
loads, as released, from the installed wheel.
"""

from __future__ import annotations

import contextlib
import functools
import importlib.util
import io
import sys
import types
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from gymnasium.spaces import Box

from arcbench.infra.config import load_yaml
from arcbench.planning.cem import CEMConfig, plan
from arcbench.planning.episodes import LatentCost
from arcbench.runtime import configure_torch
from bench.bench_scoring import _model
from bench.timing import best_rate

ANALYTIC = CEMConfig(iterations=30, samples=300, elites=30, horizon=5)
MASKING = CEMConfig(iterations=5, samples=64, elites=8, horizon=6)  # the paper's masking budget
ACTION_DIM = 10  # one chunk: frameskip 5 x 2-D actions
PLANS = 20  # analytic plans per timed call


@functools.cache
def peer_solver_class() -> type:
    """`stable_worldmodel.solver.CEMSolver` from the installed wheel, its package bare."""
    spec = importlib.util.find_spec("stable_worldmodel")
    if spec is None or spec.origin is None:
        raise SystemExit("stable-worldmodel is not installed here: run `make bench` (.bench-venv)")
    package = types.ModuleType("stable_worldmodel")
    package.__path__ = [str(Path(spec.origin).parent)]
    sys.modules["stable_worldmodel"] = package
    from stable_worldmodel.solver.cem import CEMSolver

    return CEMSolver


@dataclass
class PlanConfig:
    """What the peer's solver reads of its plan config."""

    horizon: int
    action_block: int = 1


class PeerCost:
    """The peer's `Costable` over one of our costs: candidates [B, N, H, D] -> [B, N]."""

    def __init__(self, cost) -> None:
        self.cost = cost

    def get_cost(self, info: dict, candidates: torch.Tensor) -> torch.Tensor:
        return self.cost(candidates[0].transpose(0, 1))[None]


def _peer(cost, config: CEMConfig):
    solver = peer_solver_class()(
        PeerCost(cost), num_samples=config.samples, n_steps=config.iterations,
        topk=config.elites, var_scale=config.var_scale, seed=0,
    )  # fmt: skip
    solver.configure(
        action_space=Box(-np.inf, np.inf, (1, ACTION_DIM)), n_envs=1,
        config=PlanConfig(config.horizon),
    )  # fmt: skip
    info = {"goal": torch.zeros(1, 1)}

    def one() -> None:
        with contextlib.redirect_stdout(io.StringIO()):  # it prints its solve time per plan
            solver.solve(info)

    return one


def _ours(cost, config: CEMConfig):
    generator = torch.Generator().manual_seed(0)
    return lambda: plan(cost, config.horizon, ACTION_DIM, config, generator, config.horizon)


def _noise_and_cost(cost, config: CEMConfig) -> None:
    """The work no CEM can skip: every iteration's Gaussian samples and their costs."""
    generator = torch.Generator().manual_seed(0)
    for _ in range(config.iterations):
        cost(torch.randn(config.horizon, config.samples, ACTION_DIM, generator=generator))


def _rates(cost, config: CEMConfig, plans: int) -> tuple[float, float]:
    ours, peer = _ours(cost, config), _peer(cost, config)
    rate = {
        name: best_rate(plans, lambda f=f: [f() for _ in range(plans)])
        for name, f in (("ours", ours), ("peer", peer))
    }
    return rate["ours"], rate["peer"]


def run() -> list[tuple[str, str, float, float, str]]:
    configure_torch(1)
    target = torch.linspace(-1, 1, ANALYTIC.horizon * ACTION_DIM).reshape(ANALYTIC.horizon, 1, -1)

    def analytic(actions: torch.Tensor) -> torch.Tensor:
        return ((actions - target) ** 2).sum(dim=(0, 2))

    ours, peer = _rates(analytic, ANALYTIC, PLANS)
    bound = best_rate(PLANS, lambda: [_noise_and_cost(analytic, ANALYTIC) for _ in range(PLANS)])
    from arcbench.envs.pusht import PushTEnv

    model, env = _model(load_yaml("config.yaml")), PushTEnv()
    anchor = env.sample_anchor(np.random.default_rng(0), "test")
    latent = LatentCost(model, env, anchor.goal, "official_l2")
    latent.observe(np.asarray(anchor.start))
    unrolls = MASKING.iterations * MASKING.samples  # candidate unrolls per plan
    wm_ours, wm_peer = (unrolls * r for r in _rates(latent, MASKING, 1))
    return [
        ("CEM plans, analytic cost", "plans/s", ours, peer,
         f"vs stable-worldmodel CEMSolver (goal >= 2); {1000 / ours:.2f} vs {1000 / peer:.2f} ms"),
        ("CEM plans, analytic: noise+cost bound", "plans/s", ours, bound,
         f"vs only drawing the noise and evaluating the cost; 2x the peer = {2 * peer:.0f} "
         f"plans/s, {'beyond' if 2 * peer > bound else 'within'} this bound"),
        ("CEM plans, world-model cost", "unrolls/s", wm_ours, wm_peer,
         "vs stable-worldmodel CEMSolver on the same latent cost (~1 expected)"),
    ]  # fmt: skip


if __name__ == "__main__":
    from bench import record
    from bench.__main__ import goal_of, print_rows

    rows = run()
    print_rows(rows)
    print(f"written: {record.save('peer', rows, goal_of)}")
