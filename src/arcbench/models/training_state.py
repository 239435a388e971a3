"""A training loop's whole state, kept while it runs, so that a stopped training job resumes.

At paper scale one training job runs for up to about 45 minutes (the undertraining sweep's
40-epoch MetaWorld predictor: 2,641 s on 2026-12-17), longer than what is left of a session, a
SLURM time limit or a laptop's battery, and Snakemake reruns a stopped job from its start. So a
training loop keeps, every so often, all that its next step depends on: every module's weights
(an EMA teacher's too), the optimiser's moments and step counts, and the sampling generator. It
is kept under the job's `resume/<identity>/` (`arcbench.infra.resume`: only a rerun of the very
same job, same code and inputs, finds it; written atomically; gone when the job succeeds).

A rerun loads it and goes on from that step. The weights it ends with are the bytes an
uninterrupted run writes, because each step is a function of that state alone (fixed threads,
deterministic algorithms, the learning rate a function of the step); the tests stop a loop part
way and compare.
"""

from __future__ import annotations

import io

import numpy as np
import torch
from torch import nn

from arcbench.infra.resume import Resume

UNIT = "training_state"
Part = nn.Module | torch.Tensor


class TrainingState:
    """The named parts, optimiser and generator of one training loop, and where they are kept.

    `done` counts what the loop has finished in its own unit, `counts` (optimiser steps, or
    epochs for a loop that draws its sample order once per epoch, so that it is restored at a
    boundary); the state is kept after every `every` of them."""

    def __init__(
        self,
        resume: Resume | None,
        parts: dict[str, Part],
        opt: torch.optim.Optimizer,
        gen: torch.Generator,
        counts: str,
        every: int = 1,
    ) -> None:
        self.resume, self.parts, self.opt, self.gen = resume, parts, opt, gen
        self.counts, self.every = counts, max(1, every)

    def restore(self) -> int:
        """Load the state an earlier, stopped run of the job kept; how much it had done (0: none
        kept, the loop starts from its initialisation)."""
        kept = self.resume.load(UNIT) if self.resume is not None else None
        if kept is None:
            return 0
        state = torch.load(io.BytesIO(kept["state"].tobytes()), map_location="cpu")
        with torch.no_grad():
            for name, part in self.parts.items():
                if isinstance(part, nn.Module):
                    part.load_state_dict(state["parts"][name])
                else:
                    part.copy_(state["parts"][name])
        self.opt.load_state_dict(state["opt"])
        self.gen.set_state(state["gen"])
        print(f"training: resumed from the state kept after {state['done']} {self.counts}")
        return int(state["done"])

    def keep(self, done: int) -> None:
        """Keep the state after `done` units, when `done` is a multiple of `every`."""
        if self.resume is None or done % self.every:
            return
        parts = {
            name: part.state_dict() if isinstance(part, nn.Module) else part.detach()
            for name, part in self.parts.items()
        }
        state = {"done": done, "parts": parts, "opt": self.opt.state_dict()}
        buffer = io.BytesIO()
        torch.save(state | {"gen": self.gen.get_state()}, buffer)
        self.resume.save(UNIT, {"state": np.frombuffer(buffer.getvalue(), dtype=np.uint8)})
