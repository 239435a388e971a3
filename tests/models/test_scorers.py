"""Batched scoring equals one-candidate-at-a-time scoring; tables carry the scorer class."""

from __future__ import annotations

import io

import numpy as np
import pyarrow.parquet as pq
import torch

from arcbench.envs.wall import WallEnv
from arcbench.formats import tables
from arcbench.models import scorers
from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig
from arcbench.models.predictor_adaln import AdaLNConfig, AdaLNPredictor, ProprioEncoder
from arcbench.models.world_model import WorldModel
from arcbench.pools.candidates import PoolSpec, make_pool


def _model() -> WorldModel:
    torch.manual_seed(0)
    enc = DinoVisionTransformer(
        ViTConfig(img_size=32, patch_size=8, embed_dim=16, depth=1, num_heads=2)
    )
    cfg = AdaLNConfig(
        enc_dim=16,
        pred_dim=16,
        proprio_emb_dim=8,
        action_dim=10,
        proprio_dim=2,
        depth=1,
        num_heads=2,
        grid=(4, 4),
    )
    stats = {
        "action_mean": [0.0] * 10,
        "action_std": [0.5] * 10,
        "proprio_mean": [32.0, 32.0],
        "proprio_std": [16.0, 16.0],
    }
    return WorldModel(enc, AdaLNPredictor(cfg), ProprioEncoder(2, 8), stats, image_size=32)


def _pool():
    families = (("expert", 2), ("random_iid", 3), ("zero_action", 1))
    anchors, cands = make_pool(PoolSpec("wall", "test", (0,), 3, families, 30), 0, {})
    return pq.read_table(io.BytesIO(anchors)), pq.read_table(io.BytesIO(cands))


def test_batched_scores_equal_single_candidate_scores() -> None:
    torch.use_deterministic_algorithms(True)
    model, env = _model(), WallEnv()
    anchors, cands = _pool()
    chosen = [scorers.get("official_l2"), scorers.get("repr_sim")]
    batched = scorers.score_with_model(model, env, anchors, cands, chosen, batch=512)
    single = scorers.score_with_model(model, env, anchors, cands, chosen, batch=1)
    for name in ("official_l2", "repr_sim"):
        np.testing.assert_allclose(batched[name], single[name], rtol=1e-6, atol=1e-7)
    again = scorers.score_with_model(model, env, anchors, cands, chosen[:1], batch=512)
    np.testing.assert_array_equal(
        batched["official_l2"], again["official_l2"]
    )  # same batch: bitwise
    assert np.unique(np.round(batched["official_l2"], 8)).size > 1  # candidates are told apart


def test_score_table_records_scorer_class_and_model() -> None:
    _, cands = _pool()
    scores = np.arange(cands.num_rows, dtype=float)
    out = pq.read_table(
        io.BytesIO(
            scorers.score_table(cands, scores, scorers.get("l1"), {"source": "trained locally"})
        )
    )
    meta = {k.decode(): v.decode() for k, v in out.schema.metadata.items()}
    assert (
        meta["scorer"] == "l1"
        and meta["scorer_class"] == "deployable"
        and meta["model_source"] == "trained locally"
    )
    assert out.column_names == ["anchor_id", "cand_id", "score"]


def test_diagnostic_terminal_scorers_read_terminals() -> None:
    anchors = pq.read_table(
        io.BytesIO(
            tables.to_bytes(
                "anchors",
                {
                    "env": ["umaze"],
                    "split": ["test"],
                    "seed": [0],
                    "anchor_id": [0],
                    "start": [[0.0, 0.0]],
                    "goal": [[3.0, 4.0]],
                },
            )
        )
    )
    costs = pq.read_table(
        io.BytesIO(
            tables.to_bytes(
                "costs",
                {
                    "anchor_id": [0, 0],
                    "cand_id": [0, 1],
                    "terminal": [[0.0, 0.0], [3.0, 3.0]],
                    "true_cost": [7.0, 1.0],
                    "success": [False, False],
                    "useful": [True, True],
                },
            )
        )
    )
    assert scorers.get("terminal_euclidean").klass == "diagnostic"
    np.testing.assert_allclose(
        scorers.score_terminals(anchors, costs, scorers.get("terminal_euclidean")), [5.0, 1.0]
    )
    np.testing.assert_allclose(
        scorers.score_terminals(anchors, costs, scorers.get("terminal_manhattan")), [7.0, 1.0]
    )


def test_a_score_job_refuses_non_finite_scores() -> None:
    """A world model whose objective returns NaN (or inf) writes no score table."""
    import pyarrow as pa
    import pytest

    cands = pa.table({"anchor_id": [0, 0, 1], "cand_id": [0, 1, 0]})
    for bad in (float("nan"), float("inf")):
        with pytest.raises(tables.NonFiniteScores, match="anchor_id 0, cand_id 1"):
            scorers.score_table(
                cands,
                np.array([0.1, bad, 0.3]),
                scorers.get("official_l2"),
                {"name": "local", "source": "test", "predictor_sha256": "", "encoder_sha256": ""},
            )
