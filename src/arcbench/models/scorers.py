"""Scorer registry and batched scoring of candidate pools into long-format score tables.

Every scorer has a class, recorded in every score table it writes:
- deployable: may read anchors, candidates and the model only (the latent planning objectives);
- diagnostic: reads executed terminals by design (the topology-stress terminal distances), and is
  labelled so wherever it appears;
- oracle: non-deployable, kept out of every deployable table.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np
import pyarrow as pa
import torch

from arcbench.envs.base import Env
from arcbench.formats import tables
from arcbench.infra.errors import ConfigError
from arcbench.models.objectives import OBJECTIVES
from arcbench.models.world_model import WorldModel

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
        Scorer("visual_l2", "deployable", objective="visual_l2"),
        Scorer("proprio_l2", "deployable", objective="proprio_l2"),  # the proprio-only control's
        # the second-stage scorers of the localizability probe (arcbench.probe.models): deployable,
        # they see actions, context and the frozen model's latents only
        Scorer("probe", "deployable"),
        Scorer("hard_baseline", "deployable"),
        Scorer("context_alignment", "deployable"),
        # a plug-in's own `score(context, goal, candidate_actions)` (arcbench.models.plugins)
        Scorer("plugin", "deployable"),
        Scorer("terminal_euclidean", "diagnostic", metric="euclidean"),
        Scorer("terminal_manhattan", "diagnostic", metric="manhattan"),
    )
}


def get(name: str) -> Scorer:
    if name not in SCORERS:
        raise ConfigError(f"unknown scorer '{name}'; expected one of {sorted(SCORERS)}")
    return SCORERS[name]


def _unrolled(
    model: WorldModel,
    env: Env,
    anchors: pa.Table,
    candidates: pa.Table,
    batch: int,
    progress: Callable[[int], None] | None,
) -> Iterator[tuple[slice, tuple[torch.Tensor, ...]]]:
    """Batches of (rows, (predicted visual, predicted proprio, goal visual, goal proprio)) over
    the candidate rows in table order: context and goal observations are rendered from the
    anchors' states and encoded once per anchor, candidates are unrolled `batch` rows at a time."""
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
    for lo in range(0, len(rows), batch):
        r = rows[lo : lo + batch]
        vis, prop = model.final_latents(
            ctx_v[r], ctx_p[r], model.model_actions(actions[lo : lo + batch])
        )
        yield slice(lo, lo + len(r)), (vis, prop, goal_v[r], goal_p[r])
        if progress is not None:
            progress(len(r))


def score_with_model(
    model: WorldModel,
    env: Env,
    anchors: pa.Table,
    candidates: pa.Table,
    scorer_list: list[Scorer],
    batch: int = 32,
    progress: Callable[[int], None] | None = None,
) -> dict[str, np.ndarray]:
    """Latent-objective scores of every candidate row (in the table's order) for each scorer,
    batched over anchors and candidates; every objective is evaluated on the same unroll."""
    objectives = {s.name: OBJECTIVES[s.objective] for s in scorer_list}
    scores = {name: np.empty(candidates.num_rows) for name in objectives}
    for rows, (vis, prop, gv, gp) in _unrolled(model, env, anchors, candidates, batch, progress):
        for name, objective in objectives.items():
            scores[name][rows] = objective(vis, prop, gv, gp, model.alpha).double().cpu().numpy()
    return scores


def latent_differences(
    model: WorldModel,
    env: Env,
    anchors: pa.Table,
    candidates: pa.Table,
    batch: int = 32,
    progress: Callable[[int], None] | None = None,
) -> np.ndarray:
    """Per candidate, |goal - predicted| of the final latents averaged over patches: the visual
    embedding dims, then the proprio embedding dims. The features of the latent-ridge baseline:
    deployable (anchors, candidates and the model only)."""
    out = []
    for _, (vis, prop, gv, gp) in _unrolled(model, env, anchors, candidates, batch, progress):
        diff = [(gv - vis).abs().mean(dim=-2), (gp - prop).abs().mean(dim=-2)]
        out.append(torch.cat([d.reshape(len(d), -1) for d in diff], dim=1).double().cpu().numpy())
    return np.concatenate(out)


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
    source in the schema metadata. A non-finite score is refused here, where scores are made, so
    no NaN ever reaches a stored table (`arcbench.audit.metrics.check_finite`)."""
    columns = {
        "anchor_id": candidates.column("anchor_id").to_numpy(),
        "cand_id": candidates.column("cand_id").to_numpy(),
        "score": scores,
    }
    tables.check_finite(pa.table(columns), f"scorer {scorer.name} of model {model.get('name')}")
    return tables.to_bytes(
        "scores",
        columns,
        metadata={
            "scorer": scorer.name,
            "scorer_class": scorer.klass,
            **{f"model_{k}": v for k, v in model.items()},
        },
    )
