"""The planning diagnosis: why a domain's k=1 success sits near the floor. Model quality, the
planner's budget and the success threshold are told apart by re-planning the same episodes
(the first episode seed's, same starts, goals and noise streams) while one factor changes:

- the objective: the model's latent objective, or the oracle that executes every sample in the
  simulator and ranks by true cost (a perfect world model with the true cost);
- the budget: the masking study's CEM budget, or the official evaluation's (30 x 300 x 10);
- k: 1 and the horizon (one open-loop plan per 30-step episode, as the official configs).

If the oracle also fails at the masking budget, the budget or the threshold is the limit, not
the model; if the oracle succeeds where the model fails, the model is. The masking-budget
model rows are the masking study's own episodes, re-run: they must equal them. A diagnostic
(the oracle executes candidates), listed as such; never a deployable result.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from arcbench.envs.base import Anchor, Env
from arcbench.formats import tables
from arcbench.infra.resume import Resume, kept_or_run
from arcbench.models.world_model import WorldModel
from arcbench.planning.cem import CEMConfig
from arcbench.planning.episodes import run_episode
from arcbench.planning.study import StudySpec, episode_anchor


@dataclass(frozen=True)
class Variant:
    """One re-planning of the diagnosis episodes."""

    objective: str  # the study's latent objective, or tables.ORACLE_OBJECTIVE
    budget: str  # "masking" or "official"
    planner: CEMConfig
    k: int


def _objectives(spec: StudySpec, oracle: bool) -> tuple[str, ...]:
    """The study's objective, then the oracle where this job plans it: a job of a further
    objective, or of a control sharing its action units with another family, leaves the oracle's
    rows to the primary job (they do not depend on the model's objective)."""
    return (spec.objective, tables.ORACLE_OBJECTIVE) if oracle else (spec.objective,)


def variants(spec: StudySpec, official: CEMConfig, oracle: bool = True) -> list[Variant]:
    """Both objectives at the masking budget (k=1 and k=H) and at the official one (k=H)."""
    return [
        variant
        for objective in _objectives(spec, oracle)
        for variant in (
            Variant(objective, "masking", spec.planner, 1),
            Variant(objective, "masking", spec.planner, spec.planner.horizon),
            Variant(objective, "official", official, official.horizon),
        )
    ]


# What a diagnosis row keeps of its episode: all a stopped job needs to write the row again.
OUTCOME = ("success", "final_cost", "planner_queries")


def _outcome(
    model: WorldModel, env: Env, spec: StudySpec, variant: Variant, anchor: Anchor, episode: int
) -> dict[str, bool | float | int]:
    """One episode's outcome, planned now."""
    result = run_episode(
        model, env, anchor, variant.k, variant.planner, spec.steps, variant.objective,
        spec.seeds[0], episode,
    )  # fmt: skip
    return {name: getattr(result, name) for name in OUTCOME}


def _outcome_arrays(outcome: dict[str, bool | float | int]) -> dict[str, np.ndarray]:
    return {name: np.asarray(value) for name, value in outcome.items()}


def _kept_outcome(kept: dict[str, np.ndarray]) -> dict[str, bool | float | int]:
    return {name: kept[name].item() for name in OUTCOME}  # the Python scalars planned ones are


def development_variants(spec: StudySpec, oracle: bool = True) -> list[Variant]:
    """The development episodes' re-plannings (model selection): k=1 at the masking budget,
    with the model's objective and with the oracle, whose success is the ceiling."""
    return [Variant(o, "masking", spec.planner, 1) for o in _objectives(spec, oracle)]


def run_diagnosis(
    model: WorldModel,
    env: Env,
    spec: StudySpec,
    planned: list[Variant],
    episodes: int,
    root_seed: int,
    name: str,
    progress: Callable[[int], object] | None = None,
    resume: Resume | None = None,
) -> bytes:
    """The diagnosis table of one env x model: a row per (variant of `planned`, episode) on the
    first seed's episodes (`variants` for the diagnosis, `development_variants` for the
    development episodes). With `resume`,
    each episode's outcome is kept as it ends and read back on a rerun (at paper scale the job
    runs for about an hour)."""
    seed = spec.seeds[0]
    anchors = [episode_anchor(env, root_seed, seed, i, spec.steps) for i in range(episodes)]
    rows: dict[str, list] = {c: [] for c in tables.SCHEMAS["diagnosis"].names}
    for v, variant in enumerate(planned):
        for i, anchor in enumerate(anchors):
            outcome = kept_or_run(
                resume, f"variant{v}_episode{i}", _outcome_arrays, _kept_outcome, _outcome,
                model, env, spec, variant, anchor, i,
            )  # fmt: skip
            values = {
                "env": spec.env, "model": name, "objective": variant.objective,
                "budget": variant.budget, "iterations": variant.planner.iterations,
                "samples": variant.planner.samples, "elites": variant.planner.elites,
                "seed": seed, "episode": i, "k": variant.k, **outcome,
            }  # fmt: skip
            for column, value in values.items():
                rows[column].append(value)
            if progress is not None:
                progress(1)
    return tables.to_bytes(
        "diagnosis", rows, metadata={"scorer_class": "diagnostic", "model_name": name}
    )
