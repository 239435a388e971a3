"""The localizability probe in its deployable, action-only form (the paper's section 5.2).

Inside CEM the probe scores freshly sampled action sequences, for which no per-candidate offline
context exists, so it sees the actions alone: it predicts the displacement of the agent's
planar position (the first two state dims: PointMaze's and Wall's x, y) that a sequence induces,
and its cost is the distance from the current position plus that displacement to the goal
position. CEM's horizon shrinks near the episode end, so there is one probe per plan length
L = 1..H chunks.

Its training data are the train pool's candidates, every prefix of L chunks executed in the
simulator for the position it ends in (`prefix_data`): the train split only, and the full
prefixes' terminals must equal the train costs table's bit for bit, so the targets are the
verified true-cost executions. Validation and test pools are never read.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pyarrow as pa
import torch

from arcbench.envs.base import Env
from arcbench.formats import arrays, tables
from arcbench.infra.errors import ArcbenchError
from arcbench.models.normalisation import Normalisation
from arcbench.planning.episodes import EpisodePast, executed_actions
from arcbench.probe.models import fit_estimator

POSITION = slice(0, 2)  # the planar position in the state of the probed envs


class ProbeDataError(ArcbenchError):
    """Probe training data that disagree with the verified true costs; names file and rows."""


def action_features(actions: np.ndarray) -> np.ndarray:
    """Env actions [N, T, a] -> the probe's features [N, T * a + a]: the flattened sequence and
    its sum (the sum is the displacement of an unobstructed point mass, up to scale)."""
    return np.concatenate([actions.reshape(len(actions), -1), actions.sum(axis=1)], axis=1)


def prefix_data(
    env_factory: Callable[[int], Env],
    anchors: pa.Table,
    candidates: pa.Table,
    costs: pa.Table,
    where: str,
    progress: Callable[[int], object] | None = None,
) -> bytes:
    """Every train candidate executed from its anchor's start: the env actions [N, T, a] and
    the position displacement after each of its H = T / frameskip chunks [N, H, 2], as npz.
    A full-length terminal that differs from the costs table's stops with an error naming
    `where` (the costs file) and the first differing candidate."""
    horizon = int(candidates.schema.metadata[b"horizon"])
    action_dim = int(candidates.schema.metadata[b"action_dim"])
    keys = ("anchor_id", "cand_id")
    if any(costs.column(k).to_pylist() != candidates.column(k).to_pylist() for k in keys):
        raise ProbeDataError(f"{where}: rows do not match the candidates' (anchor_id, cand_id)")
    rows = tables.anchor_rows(anchors, candidates)
    seeds = anchors.column("seed").to_numpy()[rows]
    starts = tables.list_column(anchors, "start")[rows]
    actions = tables.list_column(candidates, "actions").reshape(-1, horizon, action_dim)
    expected = tables.list_column(costs, "terminal")
    envs = {int(seed): env_factory(int(seed)) for seed in np.unique(seeds)}
    frameskip = next(iter(envs.values())).frameskip
    displacement = np.empty((len(rows), horizon // frameskip, 2))
    for seed, env in envs.items():
        idx = np.flatnonzero(seeds == seed)
        states = env.rollout(starts[idx], actions[idx])
        bad = np.flatnonzero(np.any(states[:, -1] != expected[idx], axis=1))
        if len(bad):
            first = idx[bad[0]]
            raise ProbeDataError(
                f"{where}: {len(bad)} executed terminals differ from the costs table; the first "
                f"is anchor_id {candidates.column('anchor_id')[first]}, cand_id "
                f"{candidates.column('cand_id')[first]}"
            )
        ends = states[:, frameskip::frameskip, POSITION]
        displacement[idx] = ends - starts[idx, None, POSITION]
        if progress is not None:
            progress(len(idx))
    return arrays.npz_bytes({"actions": actions, "displacement": displacement})


def fit_probes(
    data: dict[str, np.ndarray], spec: dict[str, Any], seed: int, threads: int
) -> dict[int, Any]:
    """One regressor per plan length L: the first L chunks' actions -> the displacement after
    them (`spec` a probe family of `arcbench.probe.models`, e.g. extra_trees)."""
    actions, displacement = data["actions"], data["displacement"]
    frameskip = actions.shape[1] // displacement.shape[1]
    probes = {}
    for length in range(1, displacement.shape[1] + 1):
        features = action_features(actions[:, : length * frameskip])
        probes[length] = fit_estimator(spec, features, displacement[:, length - 1], seed, threads)
    return probes


class ProbeCost:
    """The action-only probe's planning cost of samples [L, N, A] from the current state: the
    distance of current position + predicted displacement to the goal position."""

    def __init__(
        self, probes: dict[int, Any], env: Env, norm: Normalisation, goal: np.ndarray
    ) -> None:
        self.probes, self.env, self.norm = probes, env, norm
        self.goal = np.asarray(goal, dtype=np.float64)[POSITION]
        self.position = self.goal

    def observe(self, state: np.ndarray, past: EpisodePast | None = None) -> None:
        """The current position; the past does not enter an action-only probe."""
        self.position = np.asarray(state, dtype=np.float64)[POSITION]

    def __call__(self, actions: torch.Tensor) -> torch.Tensor:
        length = actions.shape[0]
        if length not in self.probes:
            raise ArcbenchError(
                f"action-only probe: no probe for plan length {length}; fitted for "
                f"{sorted(self.probes)} (the train pool's horizon bounds the planner's)"
            )
        moved = self.probes[length].predict(
            action_features(executed_actions(self.norm, self.env, actions))
        )
        cost = np.linalg.norm(self.position + moved - self.goal, axis=1)
        return torch.from_numpy(cost).float()
