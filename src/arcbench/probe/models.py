"""The terminal-ranking probe, its hard baselines and negative control, and validation-only
selection (the paper's section 3.4, Table 4).

The probe predicts the terminal displacement a candidate induces from the candidate's actions and
its context (start, goal) only, and re-ranks candidates by the predicted terminal's distance to
the goal. True terminals are training targets on `train`; every choice (family,
hyperparameters) is made on `val`; `test` is only predicted here, never scored against costs.

Model specs are plain dicts (`{"family": ..., hyperparameters}`) so that a selection is data
with a hash:
- probe families: `extra_trees` (min_samples_leaf, n_estimators), `knn` (k; standardised
  features);
- hard baselines: `linear_dynamics` (least squares displacement = W . actions + b, refit on
  train), `latent_ridge` (ridge on |goal - predicted| final latents of the frozen world model,
  predicting the true cost; alpha);
- negative control: `context_alignment` (no fitting: cosine between the summed action and the
  goal direction), on the same features.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
from sklearn.ensemble import ExtraTreesRegressor
from sklearn.linear_model import LinearRegression, Ridge
from sklearn.neighbors import KNeighborsRegressor
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from arcbench.audit import metrics
from arcbench.formats import tables
from arcbench.infra.errors import ConfigError

TERMINAL_FAMILIES = ("extra_trees", "knn", "linear_dynamics")
COST_FAMILIES = ("latent_ridge",)


@dataclass(frozen=True)
class Split:
    """One split's deployable inputs: per candidate row, action/context features, latent
    differences, the anchor's start and goal positions."""

    candidates: pa.Table
    actions: np.ndarray  # [rows, horizon * action_dim]
    context: np.ndarray  # [rows, 6]: start xy, goal xy, goal - start
    latent: np.ndarray  # [rows, latent feature dims]
    start: np.ndarray  # [rows, 2]
    goal: np.ndarray  # [rows, 2]

    @property
    def features(self) -> np.ndarray:
        summed = self.actions.reshape(len(self.actions), -1, self.action_dim).sum(axis=1)
        return np.concatenate([self.actions, summed, self.context], axis=1)

    @property
    def action_dim(self) -> int:
        return int(self.candidates.schema.metadata[b"action_dim"])


def load_split(anchors: pa.Table, candidates: pa.Table, latent: np.ndarray) -> Split:
    rows = tables.anchor_rows(anchors, candidates)
    start = tables.list_column(anchors, "start")[rows, :2]
    goal = tables.list_column(anchors, "goal")[rows, :2]
    if len(latent) != candidates.num_rows:
        raise ValueError(
            f"latent features have {len(latent)} rows, candidates {candidates.num_rows}"
        )
    return Split(
        candidates=candidates,
        actions=tables.list_column(candidates, "actions"),
        context=np.concatenate([start, goal, goal - start], axis=1),
        latent=latent,
        start=start,
        goal=goal,
    )


def spec_id(spec: dict[str, Any]) -> str:
    """`family(k=v,...)`: a readable, unique name of a spec."""
    hyper = ",".join(f"{k}={v}" for k, v in sorted(spec.items()) if k != "family")
    return f"{spec['family']}({hyper})"


def _estimator(spec: dict[str, Any], seed: int, threads: int) -> Any:
    family = spec["family"]
    if family == "extra_trees":
        return ExtraTreesRegressor(
            n_estimators=spec["n_estimators"],
            min_samples_leaf=spec["min_samples_leaf"],
            random_state=seed,
            n_jobs=threads,
        )
    if family == "knn":
        return make_pipeline(StandardScaler(), KNeighborsRegressor(n_neighbors=spec["k"]))
    if family == "linear_dynamics":
        return LinearRegression()
    if family == "latent_ridge":
        return make_pipeline(StandardScaler(), Ridge(alpha=spec["alpha"]))
    raise ConfigError(
        f"probe spec family '{family}': expected one of {TERMINAL_FAMILIES + COST_FAMILIES}"
    )


def _inputs(spec: dict[str, Any], split: Split) -> np.ndarray:
    family = spec["family"]
    if family == "linear_dynamics":
        return split.actions
    if family == "latent_ridge":
        return split.latent
    return split.features


@dataclass
class Fitted:
    """A fitted spec: predicts terminals (terminal families) or costs (cost families)."""

    spec: dict[str, Any]
    estimator: Any

    def predicted_terminals(self, split: Split) -> np.ndarray:
        if self.spec["family"] not in TERMINAL_FAMILIES:
            raise ValueError(f"{spec_id(self.spec)} predicts costs, not terminals")
        return split.start + self.estimator.predict(_inputs(self.spec, split))

    def scores(self, split: Split) -> np.ndarray:
        """Lower = preferred: predicted terminal-to-goal distance, or the predicted cost."""
        if self.spec["family"] in TERMINAL_FAMILIES:
            return np.linalg.norm(self.predicted_terminals(split) - split.goal, axis=1)
        return self.estimator.predict(_inputs(self.spec, split)).astype(np.float64)


def fit(spec: dict[str, Any], train: Split, costs: pa.Table, seed: int, threads: int = 1) -> Fitted:
    """Fit a spec on `train`: targets are the executed terminal displacements, or true costs."""
    if costs.column("cand_id").to_pylist() != train.candidates.column("cand_id").to_pylist():
        raise ValueError("train costs and candidates are not in the same row order")
    if spec["family"] in TERMINAL_FAMILIES:
        target = tables.list_column(costs, "terminal")[:, :2] - train.start
    else:
        target = costs.column("true_cost").to_numpy()
    return Fitted(spec, fit_estimator(spec, _inputs(spec, train), target, seed, threads))


def fit_estimator(
    spec: dict[str, Any], inputs: np.ndarray, target: np.ndarray, seed: int, threads: int
) -> Any:
    """The estimator of `spec` fitted on `threads` threads, set to predict on one: trees are
    built in parallel (each from its own seed: deterministic), but parallel prediction sums
    the trees in completion order; one thread keeps the bytes identical."""
    fitted = _estimator(spec, seed, threads).fit(inputs, target)
    if spec["family"] == "extra_trees":
        fitted.set_params(n_jobs=1)
    return fitted


def context_alignment(split: Split) -> np.ndarray:
    """Negative control: minus the cosine between a candidate's summed action and the goal
    direction (no fitting; prefers candidates that point at the goal, walls or not)."""
    summed = split.actions.reshape(len(split.actions), -1, split.action_dim).sum(axis=1)[:, :2]
    direction = split.goal - split.start
    norm = np.linalg.norm(summed, axis=1) * np.linalg.norm(direction, axis=1)
    cos = np.where(norm > 0, (summed * direction).sum(axis=1) / np.where(norm > 0, norm, 1), 0)
    return -cos


def evaluate_scores(candidates: pa.Table, scores: np.ndarray, costs: pa.Table) -> pd.DataFrame:
    """Per-anchor metrics of one score vector (in candidate row order) against costs."""
    table = pa.table(
        {
            "anchor_id": candidates.column("anchor_id"),
            "cand_id": candidates.column("cand_id"),
            "score": scores,
        }
    )
    return metrics.per_anchor(metrics.joined(table, costs))


def validation_summary(per: pd.DataFrame) -> dict[str, float]:
    means = metrics.useful_means(per, {"mean_top1_regret": "top1_regret", "hit@1": "hit@1"})
    return {key: means[key] for key in ("mean_top1_regret", "hit@1", "useful")}


def select(
    grid: list[dict[str, Any]],
    train: Split,
    train_costs: pa.Table,
    val: Split,
    val_costs: pa.Table,
    seed: int,
    threads: int = 1,
) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """The spec of `grid` with the lowest mean top-1 regret on `val` (useful anchors; ties: the
    earlier spec), and every spec's validation summary. Reads train and val only."""
    results = []
    for spec in grid:
        fitted = fit(spec, train, train_costs, seed, threads)
        per = evaluate_scores(val.candidates, fitted.scores(val), val_costs)
        results.append({"spec": spec, "id": spec_id(spec), **validation_summary(per)})
    best = min(range(len(results)), key=lambda i: (results[i]["mean_top1_regret"], i))
    return grid[best], results


def selection_hash(env: str, probe_spec: dict[str, Any], hard_spec: dict[str, Any]) -> str:
    """The hash a test evaluation is keyed by: what was chosen, nothing else."""
    chosen = {"env": env, "probe": probe_spec, "hard": hard_spec}
    return hashlib.sha256(json.dumps(chosen, sort_keys=True).encode()).hexdigest()


def expand_grid(families: dict[str, dict[str, list[Any]]]) -> list[dict[str, Any]]:
    """Config grid `{family: {param: [values]}}` -> the list of specs, in config order."""
    specs: list[dict[str, Any]] = []
    for family, params in families.items():
        combos: list[dict[str, Any]] = [{}]
        for name, values in params.items():
            combos = [{**c, name: v} for c in combos for v in values]
        specs += [{"family": family, **c} for c in combos]
    return specs
