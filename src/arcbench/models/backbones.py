"""The encoder swap's frozen backbones (Table 3, Figure 2, Table 7), for either model source.

Only the frozen visual backbone changes between the rows; predictor family, objective,
candidates and training budget are held fixed. Which backbones those are depends on `models`:

- `local`: the stand-ins trained in the DAG - a DINOv2-role image encoder, a V-JEPA-role video
  encoder and a random-init control - each under the local AdaLN predictor;
- `official`: the released frozen encoders - DINOv2 ViT-S/14 (JEPA-WM's own backbone, the paper's
  matched-budget DINOv2 control), V-JEPA 1 ViT-L/16, V-JEPA 2 ViT-L/16 and ViT-g/16 - each under a
  DINO-WM predictor at the encoder's width, trained in this DAG: the paper's encoder-swap world
  models are not released (the release's MetaWorld V-JEPA configs, configs only, use this
  predictor family at the encoder width).

Each backbone names the paper rows it is compared with (`paper_rows`, the comparison's row keys):
the local V-JEPA-role stand-in stands for all three V-JEPA rows, a released encoder for its own.

Pure Python on config values (no torch), because the workflow calls it while building the DAG.
"""

from __future__ import annotations

from typing import Any

from arcbench.infra.errors import ConfigError
from arcbench.models.official import FRAMESKIP, OFFICIAL_DIMS

VJEPA_PATCH = 16  # every V-JEPA encoder's patch (arcbench.models.vjepa.PATCH)
PAPER_VJEPA_ROWS = ("vjepa1_vitl16", "vjepa2_vitl16", "vjepa2_vitg16")
LOCAL_LABELS = {
    "dinov2": "DINOv2-role image encoder (local)",
    "vjepa": "V-JEPA-role video encoder (local)",
    "random": "random-init frozen control (local)",
}
LOCAL_PAPER_ROWS = {"dinov2": ("dinov2",), "vjepa": PAPER_VJEPA_ROWS, "random": ()}
OFFICIAL_LABELS = {
    "dinov2_vits14": "DINOv2 ViT-S/14 (released encoder, predictor trained here)",
    "vjepa1_vitl16": "V-JEPA 1 ViT-L/16 (released encoder, predictor trained here)",
    "vjepa2_vitl16": "V-JEPA 2 ViT-L/16 (released encoder, predictor trained here)",
    "vjepa2_vitg16": "V-JEPA 2 ViT-g/16 (released encoder, predictor trained here)",
}
OFFICIAL_PAPER_ROWS = {"dinov2_vits14": ("dinov2",)} | {name: (name,) for name in PAPER_VJEPA_ROWS}


def swap_model(name: str) -> str:
    """The model name (score and episode paths) of a released backbone's swap model."""
    return f"official_{name}"


def check_swap(config: dict[str, Any]) -> None:
    """Every released backbone is a `checkpoints:` entry, and the examples' official backbone
    is one of them; else a ConfigError naming the key."""
    names = list(config["official"]["swap"]["backbones"])
    for name in names:
        if name not in config["checkpoints"]:
            raise ConfigError(
                f"config: official.swap.backbones.{name} has no checkpoints.{name} entry "
                f"(the released file to fetch); checkpoints are {sorted(config['checkpoints'])}"
            )
    shown = config["examples"]["backbone"]["official"]
    if shown not in names:
        raise ConfigError(
            f"config: examples.backbone.official is '{shown}', expected one of "
            f"official.swap.backbones {names}"
        )


def swap_backbones(config: dict[str, Any]) -> dict[str, dict[str, str]]:
    """Backbone name -> its model name, row label and comparison key (`|`-joined paper rows),
    in table order, for the configured model source (the config checked first)."""
    check_swap(config)
    if config["models"] == "local":
        main = config["local_models"]["variant"]
        return {
            name: {
                "model": "local" if name == main else f"local_{name}",
                "label": label,
                "key": "|".join(LOCAL_PAPER_ROWS[name]),
            }
            for name, label in LOCAL_LABELS.items()
        }
    return {
        name: {
            "model": swap_model(name),
            "label": OFFICIAL_LABELS.get(
                name, f"{name} (released encoder, predictor trained here)"
            ),
            "key": "|".join(OFFICIAL_PAPER_ROWS.get(name, (name,))),
        }
        for name in official_order(config["official"]["swap"]["backbones"])
    }


def official_order(names: Any) -> list[str]:
    """The released backbones in the paper's row order, then any others by name (config
    overlays may reorder the keys; the tables must not follow)."""
    known = list(OFFICIAL_LABELS)
    return sorted(names, key=lambda n: (known.index(n) if n in known else len(known), n))


def token_grid(encoder: dict[str, Any], image_size: int) -> int:
    """Patch rows (= columns) the encoder gives a frame of `image_size` px: DINOv2 patches the
    frame itself; V-JEPA first resizes it to its `input_size` (JEPA-WM's data.img_size)."""
    if encoder["family"] == "vjepa":
        return encoder["input_size"] // VJEPA_PATCH
    return image_size // encoder["patch_size"]


def swap_arch(config: dict[str, Any], backbone: str, env: str) -> dict[str, Any]:
    """The architecture of one env's swap model on a released backbone (config
    `official.swap`): the encoder's dims and family, and the DINO-WM predictor at its width."""
    swap = config["official"]["swap"]
    encoder = dict(swap["backbones"][backbone])
    width = encoder["embed_dim"]
    grid = token_grid(encoder, swap["image_size"])
    action_dim, proprio_dim = OFFICIAL_DIMS[env]
    return {
        "encoder": encoder,
        "predictor": {
            "family": "dino_wm",
            **swap["predictor"],
            "enc_dim": width,
            "action_dim": FRAMESKIP * action_dim,
            "proprio_dim": proprio_dim,
            "grid": [grid, grid],
        },
        "image_size": swap["image_size"],
    }
