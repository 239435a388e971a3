"""The fixed-candidate-to-closed-loop gap (the paper's section 5.2): the action-only probe, which
out-ranks the latent objective on fixed candidates, deployed inside the CEM loop.

Setting (the paper does not state it; this is the issue's and the README says so): the masking
study's env, CEM budget, episode seeds and paired episodes, at k = 1. Each planner is a weight
w of the probe's cost: raw CEM (w = 0, the world model's objective alone, identical to the
masking study's k = 1 episodes), the mixtures (both costs standardised per candidate set, then
(1 - w) z(raw) + w z(probe)) and pure probe-guided CEM (w = 1). Whatever the planner, every
iteration's sampled set is scored by both, so each episode also records the probe's agreement
with the world model on the online candidate sets: the Spearman correlation of the two costs
and whether both pick the same sample (argmin agreement).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from scipy.stats import spearmanr

from arcbench.envs.base import Anchor, Env
from arcbench.formats import tables
from arcbench.infra.resume import Resume, kept_or_run
from arcbench.models.world_model import WorldModel
from arcbench.planning.action_probe import ProbeCost
from arcbench.planning.cem import CEMConfig
from arcbench.planning.episodes import Episode, EpisodePast, LatentCost, execute_episode
from arcbench.planning.study import Done, episode_anchor, episode_columns, trajectory_bytes


def standardise(cost: torch.Tensor) -> torch.Tensor:
    """Zero mean, unit (population) std over one candidate set; a constant set is all zeros
    (it orders nothing, so it must not dominate a mixture)."""
    centred = cost - cost.mean()
    std = centred.square().mean().sqrt()
    return centred / std if std > 0 else torch.zeros_like(cost)


def mix(raw: torch.Tensor, probe: torch.Tensor, weight: float) -> torch.Tensor:
    """The mixed planning cost: the raw cost itself at w = 0 and the probe's at w = 1 (so those
    planners are exactly raw and pure-probe CEM), else (1 - w) z(raw) + w z(probe)."""
    if weight == 0:
        return raw
    if weight == 1:
        return probe
    return (1 - weight) * standardise(raw) + weight * standardise(probe)


class GapCost:
    """A planner's cost from the world model's objective and the probe's, recording per CEM
    iteration the Spearman correlation of the two over the sampled set and argmin agreement."""

    def __init__(self, latent: LatentCost, probe: ProbeCost, weight: float) -> None:
        self.latent, self.probe, self.weight = latent, probe, weight
        self.spearman: list[float] = []
        self.agree: list[int] = []

    def observe(self, state: np.ndarray, past: EpisodePast | None = None) -> None:
        self.latent.observe(state, past)
        self.probe.observe(state, past)

    def __call__(self, actions: torch.Tensor) -> torch.Tensor:
        raw, probe = self.latent(actions), self.probe(actions)
        rho = spearmanr(raw.numpy(), probe.numpy()).statistic
        self.spearman.append(float(rho))  # NaN where a set's costs are constant
        self.agree.append(int(torch.argmin(raw) == torch.argmin(probe)))
        return mix(raw, probe, self.weight)


@dataclass(frozen=True)
class GapSpec:
    """One planner's episodes of the gap study (plain params of the rule)."""

    env: str
    planner: str
    weight: float
    seeds: tuple[int, ...]
    episodes: int  # per seed: episodes 0..episodes-1 of each seed, paired with raw CEM's
    k: int
    steps: int
    objective: str
    cem: CEMConfig

    @classmethod
    def from_params(cls, params: dict[str, Any]) -> GapSpec:
        return cls(
            **{k: params[k] for k in ("env", "planner", "weight", "k", "steps", "objective")},
            seeds=tuple(params["seeds"]),
            episodes=int(params["episodes"]),
            cem=CEMConfig(**params["cem"]),
        )


@dataclass(frozen=True)
class Agreement:
    """What an episode's table row keeps of its GapCost: per CEM iteration, the Spearman
    correlation of the two costs over the sampled set and whether their argmins agree."""

    spearman: list[float]
    agree: list[int]

    def as_arrays(self) -> dict[str, np.ndarray]:
        return {
            "gap_spearman": np.asarray(self.spearman, dtype=np.float64),
            "gap_agree": np.asarray(self.agree, dtype=np.int64),
        }

    @classmethod
    def from_arrays(cls, kept: dict[str, np.ndarray]) -> Agreement:
        return cls(kept["gap_spearman"].tolist(), kept["gap_agree"].tolist())


def _gap_episode(
    model: WorldModel,
    env: Env,
    spec: GapSpec,
    probes: dict[int, Any],
    anchor: Anchor,
    seed: int,
    episode: int,
) -> tuple[Episode, Agreement]:
    latent = LatentCost(model, env, anchor.goal, spec.objective)
    probe = ProbeCost(probes, env, model.normalisation, anchor.goal)
    cost = GapCost(latent, probe, spec.weight)
    result = execute_episode(model, env, anchor, spec.k, spec.cem, spec.steps, cost, seed, episode)
    return result, Agreement(cost.spearman, cost.agree)


def _episode_arrays(run: tuple[Episode, Agreement]) -> dict[str, np.ndarray]:
    return {**run[0].as_arrays(), **run[1].as_arrays()}


def _kept_episode(kept: dict[str, np.ndarray]) -> tuple[Episode, Agreement]:
    return Episode.from_arrays(kept), Agreement.from_arrays(kept)


def run_gap(
    model: WorldModel,
    env: Env,
    spec: GapSpec,
    probes: dict[int, Any],
    root_seed: int,
    progress: Callable[[int], object] | None = None,
    resume: Resume | None = None,
) -> tuple[Done, list[Agreement]]:
    """Every episode of one planner, in table order, and the agreement each recorded; starts,
    goals and noise streams are the masking study's (`episode_anchor`, `noise_seed`), so raw
    CEM repeats its k = 1 episodes exactly. With `resume`, each episode is kept as it ends and
    read back on a rerun (it depends only on its seed and episode)."""
    done, agreements = [], []
    for seed in spec.seeds:
        for i in range(spec.episodes):
            anchor = episode_anchor(env, root_seed, seed, i, spec.steps)
            unit = f"seed{seed}_episode{i}"
            result, agreement = kept_or_run(
                resume, unit, _episode_arrays, _kept_episode, _gap_episode,
                model, env, spec, probes, anchor, seed, i,
            )  # fmt: skip
            done.append((seed, i, spec.k, anchor, result))
            agreements.append(agreement)
            if progress is not None:
                progress(1)
    return done, agreements


def gap_tables(
    spec: GapSpec, model: str, done: Done, agreements: list[Agreement]
) -> tuple[bytes, bytes]:
    """The planner's episodes table (schema `gap_episodes`: the masking columns plus the
    planner, its weight and the per-iteration online agreement) and its trajectories."""
    n = len(done)
    columns = {
        **episode_columns(spec.env, model, done),
        "planner": [spec.planner] * n,
        "weight": [spec.weight] * n,
        "spearman": [a.spearman for a in agreements],
        "argmin_agree": [a.agree for a in agreements],
    }
    table = tables.to_bytes(
        "gap_episodes", columns, metadata={"scorer_class": "deployable", "model_name": model}
    )
    return table, trajectory_bytes(done)
