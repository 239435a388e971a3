"""Model-action units: env actions chunked by `frameskip` and normalised by dataset statistics.

One implementation for the two places that need it - the local predictor's training
(`arcbench.models.local`) and the frozen model's unroll (`arcbench.models.world_model`) - so a
predictor is always trained on the same units it is later asked to score in. Each caller names
the precision: training normalises in float64 and stores float32; the unroll runs in float32.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


def model_actions(actions: np.ndarray, frameskip: int) -> np.ndarray:
    """Env actions [N, T, a] -> model actions [N, T / frameskip, frameskip * a] ("(f d)":
    the env actions of a chunk concatenated, f outer), as the reference's dataset slicer."""
    n, t, a = actions.shape
    return actions.reshape(n, t // frameskip, frameskip * a)


@dataclass(frozen=True)
class Normalisation:
    """Per-dimension mean and std of model actions and of proprio (a `stats.json`, or the
    released `DATA_STATS`), with the frameskip they were computed at."""

    action_mean: np.ndarray
    action_std: np.ndarray
    proprio_mean: np.ndarray
    proprio_std: np.ndarray
    frameskip: int

    @classmethod
    def from_stats(cls, stats: dict[str, Any], frameskip: int | None = None) -> Normalisation:
        """From a stats dict; `frameskip` where the dict does not carry it."""
        return cls(
            *(np.array(stats[k]) for k in ("action_mean", "action_std")),
            *(np.array(stats[k]) for k in ("proprio_mean", "proprio_std")),
            frameskip=int(stats.get("frameskip", frameskip)),
        )

    def actions(self, actions: np.ndarray, dtype: type = np.float64) -> np.ndarray:
        """Env actions [N, T, a] -> normalised model actions [N, T / frameskip, frameskip * a],
        computed in `dtype`."""
        chunks = model_actions(np.asarray(actions, dtype=dtype), self.frameskip)
        return (chunks - self.action_mean.astype(dtype)) / self.action_std.astype(dtype)

    def unroll_actions(self, actions: np.ndarray, device: str = "cpu") -> Any:
        """Env actions [C, T, a] -> the normalised model actions an unroll takes, time first:
        float32 [T / frameskip, C, frameskip * a] on `device` (every model's `model_actions`).
        torch is imported here, not at the top: the dataset and pool jobs use this module
        without ever needing torch's import."""
        import torch

        chunks = self.actions(actions, np.float32)
        return torch.from_numpy(chunks).to(device).transpose(0, 1)

    def proprio(self, proprio: np.ndarray, dtype: type = np.float64) -> np.ndarray:
        """Raw proprio [..., p] -> normalised, computed in `dtype`."""
        x = np.asarray(proprio, dtype=dtype)
        return (x - self.proprio_mean.astype(dtype)) / self.proprio_std.astype(dtype)

    def env_actions(self, chunks: np.ndarray) -> np.ndarray:
        """Normalised model actions [L, frameskip * a] -> env actions [L * frameskip, a]: the
        inverse of `actions` ("t (f d) -> (t f) d", then `a * std + mean`)."""
        raw = np.asarray(chunks, dtype=np.float64) * self.action_std + self.action_mean
        return raw.reshape(len(raw) * self.frameskip, -1)
