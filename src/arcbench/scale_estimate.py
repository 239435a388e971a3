"""How long each rule takes at another scale, estimated from a finished run at this one.

A job's time grows with the counts its work is made of (anchors x pool seeds for a pool or a
score table, episodes for the closed loop, steps or epochs x dataset size for training), and
those counts are per scale in the config. So a run at `default` predicts `paper` per job:
measured seconds x (the job's units at the target scale / its units at the measured scale).
Rules whose work does not grow (tables, figures, audits over summaries) keep their time.

Times come from the run records (every job has one: its body's start and end), peak memory
from the `benchmark:` files where a rule has one (`arcbench.timings` reads both). The estimate is linear by construction: it
ignores caches, memory pressure and fixed per-job costs that do not grow with the counts.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from arcbench.infra.config import per_env, swept_epochs
from arcbench.timings import Job, by_rule

Counts = dict[str, Any]
Units = Callable[[Counts, dict[str, str]], float]


def _pool(counts: Counts, env: str, split: str) -> float:
    pool = counts["pools"][env][split]
    return float(pool["anchors"] * len(pool["seeds"]))


def _data(counts: Counts, env: str) -> float:
    data = counts["datasets"][env]
    return float(data["trajectories"] * data["length"])


def _heldout(counts: Counts, env: str) -> float:
    """Frames of one env's development dataset (its trajectories at the training length)."""
    return float(counts["training"]["heldout_trajectories"] * counts["datasets"][env]["length"])


def _masking_seed(counts: Counts, env: str, seed: str) -> float:
    """One seed's job of the masking study: the sweep's ks on the first seed, else the
    confirmation's."""
    cl = counts["closed_loop"]
    first = str(cl["seeds"][0]) == seed
    return float(cl["episodes"][env] * len(cl["sweep_ks"] if first else cl["confirm_ks"]))


# The closed-loop studies run one job per episode seed, and the seeds differ between scales:
# their jobs are scaled by the time per episode-run over the env's measured seeds, times the
# target study's runs (its seed jobs' units summed). rule -> (the study's config key, the
# units of one seed's job).
STUDIES: dict[str, tuple[str, Callable[[Counts, str, str], float]]] = {
    "masking_episodes": ("closed_loop", _masking_seed),
    "masking_episodes_objective": ("closed_loop", _masking_seed),  # a further objective's
    "cadence_episodes": ("cadence", lambda c, env, seed: float(c["cadence"]["episodes"][env])),
}


def _lewm_data(counts: Counts, env: str) -> float:
    entry = counts["lewm"]["datasets"][env]
    return float(entry["trajectories"] * entry["length"])


def _epochs(counts: Counts, env: str) -> float:
    return float(per_env(counts["training"]["predictor_epochs"], env))


def _all_pools(counts: Counts, envs: list[str], splits: list[str]) -> float:
    return sum(_pool(counts, e, s) for e in envs for s in splits if s in counts["pools"][e])


# What each rule's work is made of, per job (its wildcards). A rule not named here does fixed
# work (a ratio of 1).
UNITS: dict[str, Units] = {
    "dataset": lambda c, w: _data(c, w["env"]),
    "candidate_pool": lambda c, w: _pool(c, w["env"], w["split"]),
    "candidate_costs": lambda c, w: _pool(c, w["env"], w["split"]),
    "probe_features": lambda c, w: _pool(c, w["env"], w["split"]),
    "score": lambda c, w: _pool(c, w["env"], w["split"]),
    "score_plugin": lambda c, w: _pool(c, w["env"], w["split"]),
    "gap_probe": lambda c, w: _pool(c, w["env"], "train"),
    "probe_select": lambda c, w: _all_pools(c, [w["env"]], ["train", "val"]),
    "probe_evaluate": lambda c, w: _all_pools(c, [w["env"]], ["train", "val", "test"]),
    "train_encoder": lambda c, w: float(c["training"]["encoder_steps"]),
    "train_predictor": lambda c, w: _epochs(c, w["env"]) * _data(c, w["env"]),
    "train_predictor_epochs": lambda c, w: float(w["epochs"]) * _data(c, w["env"]),
    "dev_dataset": lambda c, w: _heldout(c, w["env"]),
    # every undertraining budget's predictor (the main one and the swept ones) on it
    "heldout_losses": lambda c, w: (
        (1 + len(swept_epochs(c["training"], w["env"]))) * _heldout(c, w["env"])
    ),
    "train_swap_predictor": lambda c, w: _epochs(c, w["env"]) * _data(c, w["env"]),
    "mirage_probe": lambda c, w: float(
        c["closed_loop"]["episodes"][w["env"]] * len(c["closed_loop"]["seeds"])
    ),
    "planning_diagnosis": lambda c, w: float(
        c["closed_loop"]["diagnosis"]["episodes"] * len(c["closed_loop"]["seeds"])
    ),
    "gap_episodes": lambda c, w: float(
        c["gap"]["episodes"][w["planner"]] * len(c["closed_loop"]["seeds"])
    ),
    # the end-to-end JEPA: its own dataset, its optimiser steps, its development episodes
    "lewm_dataset": lambda c, w: _lewm_data(c, w["env"]),
    "train_lewm": lambda c, w: float(c["lewm"]["steps"][w["env"]]),
    "lewm_development": lambda c, w: float(c["lewm"]["dev_episodes"][w["env"]]),
    "train_proprio_only": lambda c, w: float(c["lewm"]["steps"][w["env"]]),  # lewm's budget
    "floor_episodes": lambda c, w: (
        float(c["lewm"]["dev_episodes"][w["env"]])
        if w["study"] == "development"
        else float(c["closed_loop"]["episodes"][w["env"]] * len(c["closed_loop"]["seeds"]))
    ),
}
# A further objective's jobs do the work of the primary one's.
for _rule in ("mirage_probe", "planning_diagnosis", "lewm_development"):
    UNITS[f"{_rule}_objective"] = UNITS[_rule]


@dataclass(frozen=True)
class RuleEstimate:
    """A rule's measured total and its estimate at the target scale."""

    rule: str
    jobs: int
    measured_s: float
    estimated_s: float
    max_rss_mb: float | None

    @property
    def ratio(self) -> float:
        return self.estimated_s / self.measured_s if self.measured_s else 1.0


def estimate(jobs: list[Job], measured: Counts, target: Counts) -> list[RuleEstimate]:
    """Per rule: the measured seconds scaled job by job to the target counts. The undertraining
    sweep's predictors (one job per epoch count, a list that differs per scale) are scaled by
    their per-epoch time and summed over the target's epoch counts, less each env's own."""
    out = []
    for rule, rule_jobs in by_rule(jobs).items():
        units = UNITS.get(rule)
        if rule == "train_predictor_epochs":
            estimated = _sweep_estimate(rule_jobs, measured, target)
        elif rule in STUDIES:
            estimated = _study_estimate(rule, rule_jobs, measured, target)
        elif units is None:
            estimated = sum(j.seconds for j in rule_jobs)
        else:
            estimated = sum(
                j.seconds * units(target, j.wildcards) / units(measured, j.wildcards)
                for j in rule_jobs
            )
        memory = [j.max_rss_mb for j in rule_jobs if j.max_rss_mb is not None]
        out.append(
            RuleEstimate(
                rule,
                len(rule_jobs),
                sum(j.seconds for j in rule_jobs),
                estimated,
                max(memory) if memory else None,
            )
        )
    return out


def _sweep_estimate(jobs: list[Job], measured: Counts, target: Counts) -> float:
    units = UNITS["train_predictor_epochs"]
    per_unit: dict[tuple[str, str], list[float]] = {}
    for j in jobs:
        key = (j.wildcards["env"], j.wildcards["variant"])
        per_unit.setdefault(key, []).append(j.seconds / units(measured, j.wildcards))
    return sum(
        sum(rates) / len(rates) * units(target, {"env": env, "epochs": str(e)})
        for (env, _), rates in per_unit.items()
        for e in swept_epochs(target["training"], env)
    )


def _study_estimate(rule: str, jobs: list[Job], measured: Counts, target: Counts) -> float:
    """A closed-loop study's seed jobs: per env and model, the measured seconds per
    episode-run times the target study's episode-runs."""
    study, seed_units = STUDIES[rule]
    spent: dict[tuple[str, str], list[float]] = {}
    for j in jobs:
        env = j.wildcards["env"]
        entry = spent.setdefault((env, j.wildcards["model"]), [0.0, 0.0])
        entry[0] += j.seconds
        entry[1] += seed_units(measured, env, j.wildcards["seed"])
    return sum(
        s / units * sum(seed_units(target, env, str(seed)) for seed in target[study]["seeds"])
        for (env, _), (s, units) in spent.items()
    )
