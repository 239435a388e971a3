"""Visual examples: the representative anchor, replay against the stored costs (a real Wall pool
executed here), and the drawing."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from arcbench.envs.registry import env_factory
from arcbench.formats import tables
from arcbench.infra.config import load_yaml
from arcbench.infra.errors import ArcbenchError
from arcbench.pools.candidates import PoolSpec, make_pool
from arcbench.pools.execution import execute_pool
from arcbench.report import examples

REPO = Path(__file__).resolve().parents[2]


def test_representative_anchor_is_the_median_wrong_useful_one() -> None:
    per = pd.DataFrame(
        {
            "anchor_id": [0, 1, 2, 3, 4, 5],
            "top1_regret": [0.0, 0.3, 0.1, 0.9, 0.2, 5.0],
            "wrong": [False, True, True, True, True, True],
            "useful": [True, True, True, True, True, False],  # anchor 5 is not useful
        }
    )
    # wrong and useful: regrets 0.1 (2), 0.2 (4), 0.3 (1), 0.9 (3) -> lower median 0.2
    assert int(examples.representative_anchor(per)["anchor_id"]) == 4
    # right everywhere: the median useful anchor (regrets all 0 -> ids 0..4 -> id 2)
    right = per.assign(wrong=False, top1_regret=0.0)
    assert int(examples.representative_anchor(right)["anchor_id"]) == 2
    with pytest.raises(ArcbenchError, match="no useful anchor"):
        examples.representative_anchor(per.assign(useful=False))


@pytest.fixture(scope="module")
def wall_pool() -> tuple[pa.Table, pa.Table, pa.Table]:
    families = tuple(load_yaml(REPO / "config.yaml")["envs"]["families"]["wall"].items())
    anchors, cands = (
        pq.read_table(io.BytesIO(b))
        for b in make_pool(PoolSpec("wall", "test", (0,), 6, families, 10), 0, {})
    )
    costs = pq.read_table(io.BytesIO(execute_pool(env_factory("wall", {}), anchors, cands, 0.0)))
    return anchors, cands, costs


def _inverted_scores(costs: pa.Table) -> pa.Table:
    """A scorer that prefers the worst candidate: every useful anchor is wrong."""
    data = {
        "anchor_id": costs.column("anchor_id").to_numpy(),
        "cand_id": costs.column("cand_id").to_numpy(),
        "score": -costs.column("true_cost").to_numpy(),
    }
    return pq.read_table(io.BytesIO(tables.to_bytes("scores", data)))


def test_replays_the_pick_and_the_best_with_their_stored_costs(wall_pool) -> None:
    anchors, cands, costs = wall_pool
    ex = examples.build("wall", {}, anchors, cands, _inverted_scores(costs), costs, 4, 32)
    group = costs.to_pandas().query("anchor_id == @ex.anchor_id")
    assert ex.picked_cost == pytest.approx(group["true_cost"].max(), abs=1e-9)
    assert ex.best_cost == pytest.approx(group["true_cost"].min(), abs=1e-9)
    assert ex.steps == (0, 3, 7, 10)
    assert ex.frames.shape == (2, 4, 32, 32, 3) and ex.goal.shape == (32, 32, 3)
    np.testing.assert_array_equal(ex.frames[0, 0], ex.frames[1, 0])  # the same start
    assert not np.array_equal(ex.frames[0, -1], ex.frames[1, -1])  # different ends
    fig = examples.draw([ex, ex], "a model")
    assert len(fig.subfigs) == 2 and "anchor" in fig.subfigs[0]._suptitle.get_text()


def test_a_replay_that_disagrees_with_the_stored_cost_is_an_error(wall_pool) -> None:
    anchors, cands, costs = wall_pool
    shifted = costs.set_column(
        costs.schema.get_field_index("true_cost"),
        "true_cost",
        pa.array(costs.column("true_cost").to_numpy() + 0.5),
    )
    with pytest.raises(ArcbenchError, match=r"replayed true cost .* != stored"):
        examples.build("wall", {}, anchors, cands, _inverted_scores(costs), shifted, 4, 32)
