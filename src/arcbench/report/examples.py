"""Visual examples of misranking (the paper's encoder-swap figure): on one anchor, the candidate
the latent objective ranks first and the candidate with the lowest true cost, both re-executed
in the simulator from the same start and rendered along the way.

The anchor is the wrong anchor of median top-1 regret, a representative failure rather than the
worst one (see `representative_anchor`). Re-execution must reproduce the executed cost stored in
the pool's cost table; a replay that disagrees is an error, because a picture of a different
trajectory than the one the audit scored would be a false illustration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import pyarrow as pa
from matplotlib.figure import Figure

from arcbench.audit import metrics
from arcbench.envs.registry import env_factory
from arcbench.formats import tables
from arcbench.infra.errors import ArcbenchError
from arcbench.report.figures import ENV_NAMES, frame_strips

REPLAY_TOLERANCE = 1e-6


@dataclass(frozen=True)
class Example:
    """One anchor's two executed candidates: `frames` [2, F, size, size, 3] uint8 (row 0 the
    latent pick, row 1 the best), rendered at env steps `steps`, and the goal image."""

    env: str
    anchor_id: int
    picked: int
    best: int
    picked_cost: float
    best_cost: float
    steps: tuple[int, ...]
    frames: np.ndarray
    goal: np.ndarray


def representative_anchor(per: pd.DataFrame) -> pd.Series:
    """The useful wrong anchor of median top-1 regret (lower median; ties broken by anchor id).
    A scorer that is right on every useful anchor gets its median useful anchor instead: the
    figure then shows a correct pick and says so, rather than failing the build."""
    useful = per[per["useful"]]
    if useful.empty:
        raise ArcbenchError("no useful anchor (every candidate costs the same): nothing to show")
    wrong = useful[useful["wrong"] > 0]
    pool = (wrong if len(wrong) else useful).sort_values(
        ["top1_regret", "anchor_id"], kind="stable"
    )
    return pool.iloc[(len(pool) - 1) // 2]


def build(
    env_name: str,
    settings: dict,
    anchors: pa.Table,
    candidates: pa.Table,
    scores: pa.Table,
    costs: pa.Table,
    n_frames: int,
    size: int,
) -> Example:
    """Pick the anchor, replay its two candidates and render `n_frames` evenly spaced states."""
    joined = metrics.joined(scores, costs)
    row = representative_anchor(metrics.per_anchor(joined))
    anchor_id = int(row["anchor_id"])
    group = joined[joined["anchor_id"] == anchor_id].sort_values(
        ["true_cost", "cand_id"], kind="stable"
    )
    picked, best = int(row["top1_cand"]), int(group["cand_id"].iloc[0])
    stored = group.set_index("cand_id")["true_cost"]

    a = int(np.flatnonzero(anchors.column("anchor_id").to_numpy() == anchor_id)[0])
    start = tables.list_column(anchors, "start")[a]
    goal = tables.list_column(anchors, "goal")[a]
    horizon = int(candidates.schema.metadata[b"horizon"])
    ids = candidates.column("anchor_id").to_numpy(), candidates.column("cand_id").to_numpy()
    actions = tables.list_column(candidates, "actions")
    chosen = [int(np.flatnonzero((ids[0] == anchor_id) & (ids[1] == c))[0]) for c in (picked, best)]
    actions = actions[chosen].reshape(2, horizon, -1)

    env = env_factory(env_name, settings)(int(anchors.column("seed")[a].as_py()))
    try:
        states = env.rollout(np.stack([start, start]), actions)
        replayed = env.true_cost(states[:, -1], np.stack([goal, goal]))
        for cand, cost in zip((picked, best), replayed, strict=True):
            if abs(cost - stored[cand]) > REPLAY_TOLERANCE:
                raise ArcbenchError(
                    f"{env_name} anchor {anchor_id} candidate {cand}: replayed true cost {cost:.9g}"
                    f" != stored {stored[cand]:.9g}; the simulator no longer reproduces the pool"
                )
        steps = tuple(int(s) for s in np.linspace(0, horizon, n_frames).round())
        shown = states[:, list(steps)].reshape(2 * n_frames, -1)
        frames = env.render(shown, size).reshape(2, n_frames, size, size, 3)
        goal_image = env.render(np.array(goal[None]), size)[0]  # a copy: MuJoCo writes to it
    finally:
        env.close()
    return Example(
        env_name,
        anchor_id,
        picked,
        best,
        float(replayed[0]),
        float(replayed[1]),
        steps,
        frames,
        goal_image,
    )


def draw(examples: list[Example], model: str) -> Figure:
    """Per example two rows of frames (top: the latent pick, bottom: the best candidate) and the
    goal image in the last column, titled with the env, anchor and both executed costs."""
    n_frames = examples[0].frames.shape[1]
    fig = Figure(figsize=(1.6 * (n_frames + 1), 3.7 * len(examples)), layout="constrained")
    panels = np.atleast_1d(fig.subfigures(len(examples), 1))
    for panel, ex in zip(panels, examples, strict=True):
        axes = panel.subplots(2, n_frames + 1)
        rows = (("latent pick", ex.picked, ex.picked_cost), ("best", ex.best, ex.best_cost))
        labels = [f"{what}\ncand {cand}\ncost {cost:.3f}" for what, cand, cost in rows]
        frame_strips(axes, ex.frames, ex.goal, ex.steps, labels)
        verdict = "" if ex.picked_cost > ex.best_cost else "; no misranked anchor: the pick is best"
        panel.suptitle(f"{ENV_NAMES.get(ex.env, ex.env)}, anchor {ex.anchor_id} ({model}{verdict})")
    return fig
