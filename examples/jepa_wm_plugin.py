"""Worked plug-in 1: the local JEPA-WM stand-in, loaded through the plug-in protocol.

`arcbench.models.world_model.WorldModel` already is a `LatentWorldModel`, so the factory only
loads it. Its scores through the plug-in path are identical to the built-in `local` model's
(a test checks it). Config::

    plugins:
      jepa_wm:
        kind: latent
        factory: "jepa_wm_plugin:build"
        path: examples
        inputs:
          encoder: "results/models/{env}/dinov2/encoder.pth"
          predictor: "results/models/{env}/dinov2/predictor.pth"
        args: {alpha: 0.1, ctxt_window: 2}
"""

from __future__ import annotations

from arcbench.models.world_model import WorldModel, load_world_model


def build(encoder: str, predictor: str, alpha: float = 0.1, ctxt_window: int = 2) -> WorldModel:
    """The world model of an encoder file and a predictor checkpoint (local layouts carry their
    own architecture and normalisation statistics)."""
    return load_world_model(encoder, predictor, {"alpha": alpha, "ctxt_window": ctxt_window})
