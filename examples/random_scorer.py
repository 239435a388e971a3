"""Worked plug-in 2: a chance-level scorer, the negative control row of a plug-in audit.

A `CandidateScorer`: it ignores what it observes and scores candidates uniformly at random, so
its audit row shows what "no rank signal" looks like on the same pools (Hit@1 near
1 / candidates, Spearman near 0). Config::

    plugins:
      random:
        kind: scorer
        factory: "random_scorer:build"
        path: examples
        args: {seed: 0}
"""

from __future__ import annotations

import hashlib

import numpy as np


class RandomScorer:
    image_size = 64  # what it is shown (it does not look)

    def __init__(self, seed: int) -> None:
        self.seed = seed

    def score(
        self,
        context: dict[str, np.ndarray],
        goal: dict[str, np.ndarray],
        candidate_actions: np.ndarray,
    ) -> np.ndarray:
        """Uniform scores [C], seeded by the anchor's observations, so that a rebuild, or a
        different anchor order, gives the same bytes."""
        digest = hashlib.sha256(context["image"].tobytes() + goal["image"].tobytes()).digest()
        rng = np.random.default_rng([self.seed, int.from_bytes(digest[:8], "little")])
        return rng.random(len(candidate_actions))


def build(seed: int = 0) -> RandomScorer:
    return RandomScorer(seed)
