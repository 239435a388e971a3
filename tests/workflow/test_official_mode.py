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


# env -> the release's file name (config `checkpoints:`), env action dim, proprio dim
RELEASED = {
    "pusht": ("pt_jepa-wm.pth.tar", 2, 4),
    "metaworld": ("jepa_wm_metaworld.pth.tar", 4, 4),
    "pointmaze": ("mz_jepa-wm.pth.tar", 2, 4),
    "wall": ("wall_jepa-wm.pth.tar", 2, 2),
}


def _released_predictor(action_dim: int, proprio_dim: int) -> bytes:
    """A predictor file in the release's layout: DDP `module.` keys, optimiser state, epoch."""
    predictor = AdaLNPredictor(
        AdaLNConfig(depth=DEPTH, action_dim=5 * action_dim, proprio_dim=proprio_dim, grid=(8, 8))
    )
    proprio = ProprioEncoder(proprio_dim, 16)
    return save_bytes(
        {
            "predictor": {f"module.{k}": v for k, v in predictor.state_dict().items()},
            "proprio_encoder": {f"module.{k}": v for k, v in proprio.state_dict().items()},
            "opt": {"state": {}, "param_groups": []},
            "scaler": None,
            "epoch": 50,
        }
    )


def test_official_chain_on_released_layouts_of_every_env(tmp_path: Path) -> None:
    """All four envs with the configured (released) DATA_STATS and dims: fetch (three pinned by
    SHA-256, Wall's unpinned and recorded), scoring, Table 2 and the closed loop (one episode at
    k = 6 each, a tiny planner)."""
    torch.manual_seed(0)
    upstream = tmp_path / "upstream"
    upstream.mkdir()
    encoder = DinoVisionTransformer(ViTConfig(depth=DEPTH))  # ViT-S/14 widths, 37 x 37 grid
    enc_sha = _write(upstream / "dinov2_vits14_pretrain.pth", save_bytes(encoder.state_dict()))
    checkpoints = {
        "dinov2_vits14": {
            "url": (upstream / "dinov2_vits14_pretrain.pth").as_uri(),
            "sha256": enc_sha,
        }
    }
    shas = {}
    for env, (filename, action_dim, proprio_dim) in RELEASED.items():
        shas[env] = _write(upstream / filename, _released_predictor(action_dim, proprio_dim))
        checkpoints[f"jepa_wm_{env}"] = {
            "url": (upstream / filename).as_uri(),
            "sha256": None if env == "wall" else shas[env],
            "size": (upstream / filename).stat().st_size,
        }
    envs = sorted(RELEASED)
    overlay = {
        "scale": "smoke",
        "models": "official",
        "allow_unpinned": True,
        "checkpoints": checkpoints,
        # released widths at reduced depth, on 112-px frames (an 8 x 8 token grid, a quarter of
        # the release's 16 x 16 tokens: the token count is the only thing it changes)
        "official": {"encoder": {"depth": DEPTH}, "predictor": {"depth": DEPTH}, "image_size": 112},
        "scoring": {"envs": envs},
        "closed_loop": {"envs": envs},
        "scales": {
            "smoke": {
                "closed_loop": {
                    "seeds": [100],
                    "episodes": dict.fromkeys(envs, 1),
                    "sweep_ks": [6],
                    "planner": {"iterations": 2, "samples": 4, "elites": 2, "horizon": 6},
                }
            }
        },
    }
    wf = Workflow(repo=REPO, workdir=tmp_path / "work", overlay=overlay)
    wf.workdir.mkdir()
    scores = {env: f"results/scores/{env}/test/official/official_l2.parquet" for env in envs}
    episodes = {env: f"results/closed_loop/masking/{env}/official/episodes.parquet" for env in envs}
    wf.snakemake("results/tables/official_audits.csv", *scores.values(), *episodes.values())
    for env in envs:
        run = pq.read_table(wf.workdir / episodes[env]).to_pylist()
        assert [(r["model"], r["k"]) for r in run] == [("official", 6)], env
        table = pq.read_table(wf.workdir / scores[env])
        meta = {k.decode(): v.decode() for k, v in table.schema.metadata.items()}
        assert meta["model_source"] == "official release" and meta["scorer_class"] == "deployable"
        assert (
            meta["model_predictor_sha256"] == shas[env] and meta["model_encoder_sha256"] == enc_sha
        )
        assert table.num_rows > 0 and table.column("score").null_count == 0
    # MetaWorld's 100-step episode replans every 6 chunks (30 env steps): four plans
    assert pq.read_table(wf.workdir / episodes["metaworld"]).column("plans").to_pylist() == [4]
    audits = (wf.workdir / "results/tables/official_audits.csv").read_text()
    assert "pusht" in audits and "metaworld" in audits
    tree = json.loads(wf.arcbench("prov", scores["wall"], "--json").stdout)
    assert (upstream / "wall_jepa-wm.pth.tar").as_uri() in input_sources(tree)


def test_official_scoring_refuses_missing_data_stats(tmp_path: Path) -> None:
    """An env whose DATA_STATS are null (here MetaWorld's proprio, by overlay): scoring stops
    and says so."""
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
        "official": {
            "encoder": {"depth": DEPTH},
            "predictor": {"depth": DEPTH},
            "envs": {"metaworld": {"data_stats": {"proprio_mean": None, "proprio_std": None}}},
        },
        "scoring": {"envs": ["metaworld"]},
    }
    wf = Workflow(repo=REPO, workdir=tmp_path / "work", overlay=overlay)
    wf.workdir.mkdir()
    proc = wf.snakemake("results/scores/metaworld/test/official/official_l2.parquet", check=False)
    assert proc.returncode != 0
    log = (wf.workdir / "logs/score/metaworld/test/official.log").read_text()
    assert "normalisation statistics incomplete" in log
