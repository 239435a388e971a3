"""The official encoder swap end to end (Table 3 and Table 7 with `models: official`): each
released backbone's file is built here in its released layout (DINOv2's `dinov2_vits14`, the
V-JEPA `encoder` entries with `module.backbone.` keys) at the released widths and one block, the
DAG fetches it by SHA-256, trains a DINO-WM predictor on its frozen latents (one block, narrow
heads and MLP; its token width is the encoder's, as the release's V-JEPA world-model configs)
on frames of 8 x 8 patches (the released 16 x 16 grid is a config value that only costs time),
scores a one-anchor pool per env (its lock issued here, as a user would), runs the cadence
episodes and builds both tables through the same rules as the local stand-ins."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import torch
from conftest import REPO, Workflow, input_sources

from arcbench.models.checkpoint import load_file, save_bytes
from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig
from arcbench.models.vjepa import VARIANTS, VJepaEncoder

ENVS = ("pusht", "metaworld")
WIDTHS = {"dinov2_vits14": 384, "vjepa1_vitl16": 1024, "vjepa2_vitl16": 1024, "vjepa2_vitg16": 1408}


def _released(name: str) -> bytes:
    """One block of the released architecture, in the released file layout."""
    if name == "dinov2_vits14":
        return save_bytes(DinoVisionTransformer(ViTConfig(depth=1)).state_dict())
    encoder = VJepaEncoder(VARIANTS[name].__class__(**{**VARIANTS[name].as_dict(), "depth": 1}))
    return save_bytes(
        {"encoder": {f"module.backbone.{k}": v for k, v in encoder.state_dict().items()}}
    )


def _overlay(upstream: Path, locks: Path) -> dict:
    checkpoints = {}
    for name in WIDTHS:
        data = _released(name)
        (upstream / name).write_bytes(data)
        checkpoints[name] = {
            "url": (upstream / name).as_uri(),
            "sha256": hashlib.sha256(data).hexdigest(),
        }
    small = {"trajectories": 2, "length": 30}
    return {
        "scale": "smoke",
        "models": "official",
        "locks": str(locks),
        "checkpoints": checkpoints,
        "official": {
            "swap": {
                "image_size": 8 * 14,
                "predictor": {"depth": 1, "num_heads": 2, "mlp_dim": 64},
                "backbones": {
                    name: {
                        "depth": 1,
                        **({} if name == "dinov2_vits14" else {"input_size": 8 * 16}),
                    }
                    for name in WIDTHS
                },
            }
        },
        "local_models": {"predictor_batch": 4},
        "closed_loop": {"steps": {"metaworld": 30}},
        "scales": {
            "smoke": {
                "datasets": {"pusht": small, "metaworld": small},
                "pools": {env: {"test": {"seeds": [0], "anchors": 1}} for env in ENVS},
                "cadence": {
                    "seeds": [200],
                    "planner": {"iterations": 1, "samples": 4, "elites": 2, "horizon": 6},
                },
            }
        },
    }


def test_released_backbones_run_tables_3_and_7_through_the_local_rules(tmp_path: Path) -> None:
    torch.manual_seed(0)
    upstream = tmp_path / "upstream"
    upstream.mkdir()
    overlay = _overlay(upstream, tmp_path / "locks")
    wf = Workflow(repo=REPO, workdir=tmp_path / "work", overlay=overlay)
    wf.workdir.mkdir()
    for env in ENVS:
        issue = ["lock", "issue", "--env", env, "--reason", "test: a one-anchor pool"]
        where = ["--config", str(REPO / "config.yaml"), "--configfile", str(wf.write_overlay())]
        assert wf.arcbench(*issue, *where).returncode == 0
    tables = ["results/tables/vjepa_encoder_swap.csv", "results/tables/vjepa_masking.csv"]
    figures = [
        f"results/figures/{name}.png" for name in ("vjepa_mirage_examples", "vjepa_replan_k")
    ]
    wf.snakemake(*tables, *figures)
    assert all((wf.workdir / f).stat().st_size > 0 for f in figures)  # Figures 2 and 6
    swap = pd.read_csv(wf.workdir / tables[0])
    models = [f"official_{name}" for name in WIDTHS]
    # backbone-major, as the local table; each row keyed to its own paper row
    assert list(swap["backbone"]) == [name for name in WIDTHS for _ in ENVS]
    assert list(swap["env"]) == list(ENVS) * 4
    assert list(swap["key"][::2]) == ["dinov2", "vjepa1_vitl16", "vjepa2_vitl16", "vjepa2_vitg16"]
    assert swap["backbone_label"].str.contains("released encoder, predictor trained here").all()
    assert swap["anchors"].tolist() == [1] * 8
    cadence = pd.read_csv(wf.workdir / tables[1])
    assert list(cadence["model"]) == models * 2  # env-major
    assert (cadence["k1_episodes"] == 1).all() and (cadence["k6_episodes"] == 1).all()
    for name, width in WIDTHS.items():
        where = f"results/scores/pusht/test/official_{name}/official_l2.parquet"
        table = pq.read_table(wf.workdir / where)
        meta = {k.decode(): v.decode() for k, v in table.schema.metadata.items()}
        assert meta["model_encoder_sha256"] == overlay["checkpoints"][name]["sha256"]
        assert meta["model_source"] == f"released {name} encoder, predictor trained in this DAG"
        assert table.num_rows == 32 and table.column("score").null_count == 0
        # the trained predictor is in the released DINO-WM layout at the encoder's width
        parts = load_file(wf.workdir / f"results/models/pusht/swap/{name}/predictor.pth")
        assert parts["predictor"]["pos_embedding"].shape == (1, 4 * 64, width + 20 + 10)
        assert parts["action_encoder"]["patch_embed.weight"].shape == (10, 10, 1)
        assert parts["arch"]["encoder"]["family"] == (
            "dinov2" if name == "dinov2_vits14" else "vjepa"
        )
    tree = json.loads(
        wf.arcbench(
            "prov", "results/models/pusht/swap/vjepa2_vitg16/predictor.pth", "--json"
        ).stdout
    )
    assert tree["job"]["rule"] == "train_swap_predictor"
    sources = input_sources(tree)
    assert (upstream / "vjepa2_vitg16").as_uri() in sources
