"""Official mode end to end: the fetch and scoring rules on `file://` checkpoints in the released
layouts (built here with the released key names and shapes, at reduced depth set by config)."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pyarrow.parquet as pq
import torch
from conftest import REPO, Workflow, input_sources

from arcbench.models.checkpoint import save_bytes
from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig
from arcbench.models.predictor_adaln import AdaLNConfig, AdaLNPredictor, ProprioEncoder

DEPTH = 1  # the released models have 12 (encoder) and 6 (predictor) blocks; same widths here


def _write(path: Path, data: bytes) -> str:
    path.write_bytes(data)
    return hashlib.sha256(data).hexdigest()


def test_official_scoring_on_released_layouts(tmp_path: Path) -> None:
    torch.manual_seed(0)
    encoder = DinoVisionTransformer(ViTConfig(depth=DEPTH))  # ViT-S/14 widths, 37 x 37 grid
    predictor = AdaLNPredictor(AdaLNConfig(depth=DEPTH))  # Push-T: action 10, proprio 4
    proprio = ProprioEncoder(4, 16)
    upstream = tmp_path / "upstream"
    upstream.mkdir()
    enc_sha = _write(upstream / "dinov2_vits14_pretrain.pth", save_bytes(encoder.state_dict()))
    released = {
        "predictor": {f"module.{k}": v for k, v in predictor.state_dict().items()},
        "proprio_encoder": {f"module.{k}": v for k, v in proprio.state_dict().items()},
        "opt": {"state": {}, "param_groups": []},
        "scaler": None,
        "epoch": 50,
    }
    pred_sha = _write(upstream / "pt_jepa-wm.pth.tar", save_bytes(released))
    overlay = {
        "scale": "smoke",
        "models": "official",
        "checkpoints": {
            "dinov2_vits14": {
                "url": (upstream / "dinov2_vits14_pretrain.pth").as_uri(),
                "sha256": enc_sha,
            },
            "jepa_wm_pusht": {
                "url": (upstream / "pt_jepa-wm.pth.tar").as_uri(),
                "sha256": pred_sha,
            },
        },
        "official": {
            "encoder": {"depth": DEPTH},
            "predictor": {"depth": DEPTH},
            "envs": {
                "pusht": {
                    "data_stats": {
                        "proprio_mean": [256.0, 256.0, 0.0, 0.0],
                        "proprio_std": [100.0, 100.0, 50.0, 50.0],
                    }
                }
            },
        },
        "scoring": {"envs": ["pusht"]},
        # the closed loop on the released layout with a tiny planner: one episode at k = 6
        "closed_loop": {"envs": ["pusht"]},
        "scales": {
            "smoke": {
                "closed_loop": {
                    "seeds": [100],
                    "episodes": {"pusht": 1},
                    "sweep_ks": [6],
                    "planner": {"iterations": 2, "samples": 4, "elites": 2, "horizon": 6},
                }
            }
        },
    }
    wf = Workflow(repo=REPO, workdir=tmp_path / "work", overlay=overlay)
    wf.workdir.mkdir()
    target = "results/scores/pusht/test/official/official_l2.parquet"
    episodes = "results/closed_loop/masking/pusht/official/episodes.parquet"
    wf.snakemake(target, episodes)
    run = pq.read_table(wf.workdir / episodes).to_pylist()
    assert [(r["model"], r["k"], r["plans"], r["planner_queries"]) for r in run] == [
        ("official", 6, 1, 8)
    ]
    table = pq.read_table(wf.workdir / target)
    meta = {k.decode(): v.decode() for k, v in table.schema.metadata.items()}
    assert meta["model_source"] == "official release" and meta["scorer_class"] == "deployable"
    assert meta["model_predictor_sha256"] == pred_sha and meta["model_encoder_sha256"] == enc_sha
    assert table.num_rows == 3 * 32 and table.column("score").null_count == 0
    tree = json.loads(wf.arcbench("prov", target, "--json").stdout)
    sources = input_sources(tree)
    assert (upstream / "pt_jepa-wm.pth.tar").as_uri() in sources


def test_official_scoring_refuses_missing_data_stats(tmp_path: Path) -> None:
    """MetaWorld's released DATA_STATS are not configured: scoring stops and says so."""
    torch.manual_seed(0)
    upstream = tmp_path / "upstream"
    upstream.mkdir()
    enc_sha = _write(
        upstream / "enc.pth", save_bytes(DinoVisionTransformer(ViTConfig(depth=DEPTH)).state_dict())
    )
    cfg = AdaLNConfig(depth=DEPTH, action_dim=20)
    parts = {
        "predictor": AdaLNPredictor(cfg).state_dict(),
        "proprio_encoder": ProprioEncoder(4, 16).state_dict(),
        "epoch": 1,
    }
    pred_sha = _write(upstream / "mw.pth.tar", save_bytes(parts))
    overlay = {
        "scale": "smoke",
        "models": "official",
        "checkpoints": {
            "dinov2_vits14": {"url": (upstream / "enc.pth").as_uri(), "sha256": enc_sha},
            "jepa_wm_metaworld": {
                "url": (upstream / "mw.pth.tar").as_uri(),
                "sha256": pred_sha,
                "size": (upstream / "mw.pth.tar").stat().st_size,  # config pins the release's size
            },
        },
        "official": {"encoder": {"depth": DEPTH}, "predictor": {"depth": DEPTH}},
        "scoring": {"envs": ["metaworld"]},
    }
    wf = Workflow(repo=REPO, workdir=tmp_path / "work", overlay=overlay)
    wf.workdir.mkdir()
    proc = wf.snakemake("results/scores/metaworld/test/official/official_l2.parquet", check=False)
    assert proc.returncode != 0
    log = (wf.workdir / "logs/score/metaworld/test/official.log").read_text()
    assert "normalisation statistics incomplete" in log
