"""A trained predictor's held-out loss: its own training loss on a development dataset.

The local predictors' schedules (epochs and learning rate, per env) are chosen on this number,
never on a reported table, and the undertraining control sets it beside each budget's test-pool
regret. So the loss is exactly the one the predictor was trained on (teacher forcing plus the
rollout steps, `arcbench.models.train`), over every window of trajectories drawn from a random
stream that no training set and no pool shares.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch

from arcbench.models.local import training_arrays
from arcbench.models.train import _window_loss
from arcbench.models.world_model import WorldModel


def heldout_losses(
    model: WorldModel,
    latents: np.ndarray,
    data: dict[str, np.ndarray],
    hist: int,
    rollout_steps: int,
    progress: Callable[[int], None] | None = None,
) -> np.ndarray:
    """float64 [T]: per development trajectory, the mean training loss over its windows of
    `hist + rollout_steps` frames, in the units the model was trained in (the normalisation
    statistics its checkpoint carries). `latents`: the dataset's frames through the model's
    encoder (`encode_frames`), which budgets on one encoder share. One batch per trajectory:
    every window has the same shape, so the batch mean is the mean of the windows' losses."""
    latents = torch.from_numpy(latents)
    actions, proprio = training_arrays(data, model.stats)
    span = hist + rollout_steps - 1
    frames = np.arange(latents.shape[1] - span)[:, None] + np.arange(span + 1)[None]
    out = np.empty(len(latents))
    with torch.inference_mode():
        for t in range(len(latents)):
            z = latents[t][frames].to(model.device)  # [W, span + 1, N, E]
            p = model.proprio_encoder(
                torch.from_numpy(proprio[t][frames]).to(model.device), model.tokens
            )
            a = torch.from_numpy(actions[t][frames[:, :span]]).to(model.device)
            out[t] = float(_window_loss(model.predictor, z, p, a, hist, rollout_steps))
            if progress is not None:
                progress(1)
    return out
