"""Scorer registry and batched scoring of candidate pools into long-format score tables.

Every scorer has a class, recorded in every score table it writes:
- deployable: may read anchors, candidates and the model only (the latent planning objectives);
- diagnostic: reads executed terminals by design (the topology-stress terminal distances), and is
  labelled so wherever it appears;
- oracle: non-deployable, kept out of every deployable table.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pyarrow as pa

from arcbench import tables
from arcbench.envs.base import Env
from arcbench.errors import ConfigError
from arcbench.models.world_model import WorldModel
from arcbench.objectives import OBJECTIVES

CLASSES = ("deployable", "diagnostic", "oracle")


@dataclass(frozen=True)
class Scorer:
    name: str
    klass: str
    objective: str | None = None  # for model scorers
    metric: str | None = None  # for terminal-distance diagnostics: euclidean | manhattan


SCORERS = {
    s.name: s
    for s in (
        Scorer("official_l2", "deployable", objective="official_l2"),
        Scorer("l1", "deployable", objective="l1"),
        Scorer("repr_sim", "deployable", objective="repr_sim"),
        Scorer("terminal_euclidean", "diagnostic", metric="euclidean"),
        Scorer("terminal_manhattan", "diagnostic", metric="manhattan"),
    )
}


def get(name: str) -> Scorer:
    if name not in SCORERS:
        raise ConfigError(f"unknown scorer '{name}'; expected one of {sorted(SCORERS)}")
    return SCORERS[name]


def score_with_model(
    model: WorldModel,
    env: Env,
    anchors: pa.Table,
    candidates: pa.Table,
    scorer_list: list[Scorer],
    batch: int = 512,
    progress: Callable[[int], None] | None = None,
) -> dict[str, np.ndarray]:
    """Latent-objective scores of every candidate row (in the table's order) for each scorer,
    batched over anchors and candidates: context and goal observations are rendered from the
    anchors' states and encoded once per anchor, candidates are unrolled `batch` rows at a time,
    and every objective is evaluated on the same unroll."""
    objectives = {s.name: OBJECTIVES[s.objective] for s in scorer_list}
    starts = tables.list_column(anchors, "start")
    goals = tables.list_column(anchors, "goal")
    states = np.concatenate([starts, goals])
    z = model.encode(env.render(states, model.image_size))
    p = model.proprio_features(env.proprio(states))
    n = len(starts)
    ctx_v, goal_v, ctx_p, goal_p = z[:n], z[n:], p[:n], p[n:]
    rows = tables.anchor_rows(anchors, candidates)
    horizon = int(candidates.schema.metadata[b"horizon"])
    actions = tables.list_column(candidates, "actions")
    actions = actions.reshape(len(actions), horizon, -1)
    scores = {name: np.empty(len(rows)) for name in objectives}
    for lo in range(0, len(rows), batch):
        r = rows[lo : lo + batch]
        vis, prop = model.final_latents(
            ctx_v[r], ctx_p[r], model.model_actions(actions[lo : lo + batch])
        )
        for name, objective in objectives.items():
            cost = objective(vis, prop, goal_v[r], goal_p[r], model.alpha)
            scores[name][lo : lo + batch] = cost.double().cpu().numpy()
        if progress is not None:
            progress(len(r))
    return scores


def score_terminals(anchors: pa.Table, costs: pa.Table, scorer: Scorer) -> np.ndarray:
    """Diagnostic: distance from each executed terminal to the goal (reads `costs` by design)."""
    goals = tables.list_column(anchors, "goal")
    rows = tables.anchor_rows(anchors, costs)
    delta = tables.list_column(costs, "terminal")[:, :2] - goals[rows, :2]
    if scorer.metric == "euclidean":
        return np.linalg.norm(delta, axis=1)
    return np.abs(delta).sum(axis=1)


def score_table(
    candidates: pa.Table, scores: np.ndarray, scorer: Scorer, model: dict[str, str]
) -> bytes:
    """Long-format score table (anchor_id, cand_id, score) with the scorer's class and the model's
    source in the schema metadata."""
    return tables.to_bytes(
        "scores",
        {
            "anchor_id": candidates.column("anchor_id").to_numpy(),
            "cand_id": candidates.column("cand_id").to_numpy(),
            "score": scores,
        },
        metadata={
            "scorer": scorer.name,
            "scorer_class": scorer.klass,
            **{f"model_{k}": v for k, v in model.items()},
        },
    )
