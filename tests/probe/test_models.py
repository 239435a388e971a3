"""The probe's models and validation-only selection on hand-built pools with a known answer."""

from __future__ import annotations

import io

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from arcbench.formats import tables
from arcbench.infra.errors import ConfigError
from arcbench.pools import locks
from arcbench.probe import models as probe

HORIZON, ACTION_DIM, CANDS = 3, 2, 6


def _split(n_anchors: int, seed: int) -> tuple[probe.Split, pa.Table]:
    """Open-plane pools: the terminal is start + the sum of the actions, cost = distance to goal."""
    rng = np.random.default_rng(seed)
    starts = rng.uniform(-1, 1, (n_anchors, 2))
    goals = rng.uniform(-1, 1, (n_anchors, 2))
    anchors = tables.to_bytes(
        "anchors",
        {"env": ["wall"] * n_anchors, "split": ["x"] * n_anchors, "seed": [seed] * n_anchors,
         "anchor_id": np.arange(n_anchors), "start": starts, "goal": goals},
    )  # fmt: skip
    a_ids = np.repeat(np.arange(n_anchors), CANDS)
    actions = rng.uniform(-0.5, 0.5, (n_anchors * CANDS, HORIZON * ACTION_DIM))
    cands = tables.to_bytes(
        "candidates",
        {"anchor_id": a_ids, "cand_id": np.tile(np.arange(CANDS), n_anchors),
         "family": ["random"] * len(a_ids), "actions": actions},
        metadata={"horizon": HORIZON, "action_dim": ACTION_DIM},
    )  # fmt: skip
    terminal = starts[a_ids] + actions.reshape(-1, HORIZON, ACTION_DIM).sum(axis=1)
    cost = np.linalg.norm(terminal - goals[a_ids], axis=1)
    costs = tables.to_bytes(
        "costs",
        {"anchor_id": a_ids, "cand_id": np.tile(np.arange(CANDS), n_anchors), "terminal": terminal,
         "true_cost": cost, "success": cost < 0.1, "useful": [True] * len(a_ids)},
    )  # fmt: skip
    a, c, k = (pq.read_table(io.BytesIO(b)) for b in (anchors, cands, costs))
    latent = np.abs(terminal - goals[a_ids])  # a stand-in latent difference: informative
    return probe.load_split(a, c, latent), k


def test_linear_dynamics_recovers_open_plane_dynamics() -> None:
    train, train_costs = _split(40, 0)
    test, test_costs = _split(10, 1)
    fitted = probe.fit({"family": "linear_dynamics"}, train, train_costs, seed=0)
    np.testing.assert_allclose(
        fitted.predicted_terminals(test), tables.list_column(test_costs, "terminal"), atol=1e-9
    )
    per = probe.evaluate_scores(test.candidates, fitted.scores(test), test_costs)
    assert per["top1_regret"].max() < 1e-9 and per["hit@1"].all()


def test_selection_uses_val_only_and_picks_the_best_there() -> None:
    train, train_costs = _split(40, 0)
    val, val_costs = _split(20, 2)
    grid = [{"family": "knn", "k": 40}, {"family": "linear_dynamics"}]
    chosen, results = probe.select(grid, train, train_costs, val, val_costs, seed=0)
    assert chosen == {"family": "linear_dynamics"}
    assert [r["id"] for r in results] == ["knn(k=40)", "linear_dynamics()"]
    assert results[1]["mean_top1_regret"] < results[0]["mean_top1_regret"]


def test_cost_family_and_negative_control() -> None:
    train, train_costs = _split(40, 0)
    test, _ = _split(10, 1)
    ridge = probe.fit({"family": "latent_ridge", "alpha": 1.0}, train, train_costs, seed=0)
    assert ridge.scores(test).shape == (test.candidates.num_rows,)
    with pytest.raises(ValueError, match="predicts costs"):
        ridge.predicted_terminals(test)
    control = probe.context_alignment(test)
    assert control.min() >= -1 - 1e-12 and control.max() <= 1 + 1e-12
    with pytest.raises(ConfigError, match="family 'nope'"):
        probe.fit({"family": "nope"}, train, train_costs, seed=0)


def test_grid_expansion_and_selection_hash() -> None:
    grid = probe.expand_grid({"extra_trees": {"n_estimators": [10], "min_samples_leaf": [1, 5]},
                              "linear_dynamics": {}})  # fmt: skip
    assert [probe.spec_id(s) for s in grid] == [
        "extra_trees(min_samples_leaf=1,n_estimators=10)",
        "extra_trees(min_samples_leaf=5,n_estimators=10)",
        "linear_dynamics()",
    ]
    a = probe.selection_hash("wall", grid[0], grid[2])
    assert (
        a
        == probe.selection_hash("wall", dict(grid[0]), grid[2])
        != probe.selection_hash("wall", grid[1], grid[2])
    )


def test_locked_split_is_evaluated_once_per_selection(tmp_path) -> None:
    locks.evaluate_once(tmp_path, "wall", "split-a", "selection-1")
    locks.evaluate_once(tmp_path, "wall", "split-a", "selection-1")  # a rerun: passes
    with pytest.raises(locks.SecondEvaluation, match="already evaluated under selection"):
        locks.evaluate_once(tmp_path, "wall", "split-a", "selection-2")
    locks.evaluate_once(tmp_path, "wall", "split-b", "selection-2")  # another locked split
