"""Bring your own world model: the plug-in protocol, and scoring a pool with a plug-in.

A plug-in is named in config by import path and arguments::

    plugins:
      mine:
        kind: latent                   # latent (default: a LatentWorldModel) or scorer
        factory: "mypkg.wm:build"      # module:callable, imported from `path` first
        path: plugins                  # folder prepended to sys.path (relative: the checkout's)
        args: {width: 256}             # keyword arguments of the factory
        inputs: {weights: "results/models/{env}/mine.pt"}  # files the DAG must provide ({env})

The factory is called with `args` plus each `inputs` path (by its key) and returns what its
`kind` says (the DAG needs the kind before anything is imported: it decides the score tables):

- a `LatentWorldModel` (what `arcbench.models.world_model.WorldModel` already is): it encodes
  observations, unrolls candidate actions from a context, and is scored by the configured
  latent objectives (`scoring.scorers`, with its own `alpha`), exactly as the built-in models;
- a `CandidateScorer`, for models that are not latent unrollers: one
  `score(context, goal, candidate_actions) -> scores` call per anchor, scored as `plugin`.

Shapes and units (per anchor; C candidates of T env steps):
- `context`, `goal`: {"image": uint8 [H, W, 3] rendered at the plug-in's `image_size`,
  "proprio": float64 [p] in the env's units} - what a deployed planner observes;
- `candidate_actions`: float64 [C, T, a] env actions (T = 30: 6 chunks of frameskip 5);
- returned scores: float [C], lower = preferred, finite.

The score rule runs a plug-in under the same OS-level trace, leakage audit and provenance as
the built-in models; its source files (the module's file, or every `.py` of its package) are
part of the job's code fingerprint, so an edit to the plug-in re-scores it.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable
from typing import Any, Protocol, runtime_checkable

import numpy as np
import pyarrow as pa
import torch

from arcbench.envs.base import Env
from arcbench.formats import tables
from arcbench.infra.errors import ArcbenchError
from arcbench.models import scorers
from arcbench.models.normalisation import Normalisation
from arcbench.models.plugin_specs import PluginSpec
from arcbench.models.world_model import load_world_model

PLUGIN_SCORER = "plugin"  # the scorer name of a CandidateScorer's scores


class PluginError(ArcbenchError):
    """A plug-in failed to import or build, or returned what the protocol does not allow."""


@runtime_checkable
class LatentWorldModel(Protocol):
    """A frozen latent world model (the built-in `WorldModel` satisfies it)."""

    image_size: int  # observations are rendered at image_size x image_size
    alpha: float  # proprio weight of the latent objectives

    def encode(self, images: np.ndarray) -> torch.Tensor:
        """uint8 [B, H, W, 3] -> visual latents [B, N, E]."""

    def proprio_features(self, proprio: np.ndarray) -> torch.Tensor:
        """Env-unit proprio [B, p] -> proprio latents [B, N, P]."""

    def model_actions(self, actions: np.ndarray) -> torch.Tensor:
        """Env-unit actions [C, T, a] -> the model's actions [H, C, A] (H plan steps)."""

    def final_latents(
        self, ctx_v: torch.Tensor, ctx_p: torch.Tensor, actions: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Context latents [C, N, *] and model actions [H, C, A] -> the predicted visual and
        proprio latents after the last action, [C, N, *] each."""


@runtime_checkable
class PlanningWorldModel(LatentWorldModel, Protocol):
    """A LatentWorldModel the CEM planner can drive in the closed loop (config
    `closed_loop: true`): CEM samples in the model's normalised action units, so it also needs
    the normalisation that maps them to env actions and back."""

    normalisation: Normalisation


@runtime_checkable
class CandidateScorer(Protocol):
    """Any scorer of candidate action sequences from what a planner observes."""

    image_size: int

    def score(
        self,
        context: dict[str, np.ndarray],
        goal: dict[str, np.ndarray],
        candidate_actions: np.ndarray,
    ) -> np.ndarray:
        """See the module docstring for shapes and units; lower = preferred."""


PROTOCOLS: dict[str, tuple[type, str]] = {
    "latent": (
        LatentWorldModel,
        "encode, proprio_features, model_actions, final_latents, image_size, alpha",
    ),
    "scorer": (CandidateScorer, "score, image_size"),
}


def load_plugin(spec: PluginSpec, inputs: dict[str, str]) -> LatentWorldModel | CandidateScorer:
    """Import the factory and build the plug-in; every failure names the plug-in."""
    if spec.path and spec.path not in sys.path:
        sys.path.insert(0, spec.path)
    try:
        factory: Callable[..., Any] = getattr(
            importlib.import_module(spec.module), spec.factory.partition(":")[2]
        )
        plugin = factory(**spec.args, **inputs)
    except Exception as err:
        raise PluginError(
            f"plug-in '{spec.name}' ({spec.factory}) failed to build: {err!r}"
        ) from err
    protocol, needs = PROTOCOLS[spec.kind]
    if not isinstance(plugin, protocol):
        raise PluginError(
            f"plug-in '{spec.name}' ({spec.factory}) is configured as kind '{spec.kind}' but "
            f"returned {type(plugin).__name__}, which lacks the {protocol.__name__} protocol "
            f"({needs})"
        )
    return plugin


def planning_model(inputs: Any, settings: dict[str, Any]) -> PlanningWorldModel:
    """The model a closed-loop job plans with: the configured plug-in (its declared inputs from
    the job's `inputs`), or the built-in world model of the encoder and predictor files."""
    if "plugin" not in settings:  # (the proprio-only control has no encoder file)
        return load_world_model(
            getattr(inputs, "encoder", None),
            inputs.predictor,
            settings["official"],
            settings["device"],
        )
    spec = PluginSpec(**settings["plugin"])
    model = load_plugin(spec, {k: inputs[k] for k in spec.inputs})
    if not isinstance(model, PlanningWorldModel):
        raise PluginError(
            f"plug-in '{spec.name}' ({spec.factory}) is configured with closed_loop: true but "
            f"{type(model).__name__} has no `normalisation` (the planner's action units)"
        )
    return model


def checked(name: str, scores: Any, expected: int, where: str) -> np.ndarray:
    """Scores as float64 [expected], else a PluginError naming the plug-in and what it gave."""
    out = np.asarray(scores, dtype=np.float64)
    if out.shape != (expected,):
        raise PluginError(
            f"plug-in '{name}' returned scores of shape {out.shape} {where}, expected ({expected},)"
        )
    if not np.isfinite(out).all():
        bad = int(np.flatnonzero(~np.isfinite(out))[0])
        raise PluginError(
            f"plug-in '{name}' returned a non-finite score ({out[bad]}) {where} at candidate {bad}"
        )
    return out


def score_with_scorer(
    name: str,
    plugin: CandidateScorer,
    env: Env,
    anchors: pa.Table,
    candidates: pa.Table,
    progress: Callable[[int], None] | None = None,
) -> np.ndarray:
    """A CandidateScorer's scores of every candidate row (table order), one call per anchor."""
    starts, goals = (tables.list_column(anchors, k) for k in ("start", "goal"))
    rows = tables.anchor_rows(anchors, candidates)
    horizon = int(candidates.schema.metadata[b"horizon"])
    actions = tables.list_column(candidates, "actions")
    actions = actions.reshape(len(actions), horizon, -1)
    scores = np.empty(candidates.num_rows)
    ids = anchors.column("anchor_id").to_pylist()
    for a, anchor_id in enumerate(ids):
        mine = np.flatnonzero(rows == a)
        states = np.stack([starts[a], goals[a]])
        images, proprio = env.render(states, plugin.image_size), env.proprio(states)
        context = {"image": images[0], "proprio": proprio[0]}
        goal = {"image": images[1], "proprio": proprio[1]}
        out = plugin.score(context, goal, actions[mine].copy())
        scores[mine] = checked(name, out, len(mine), f"for anchor {anchor_id}")
        if progress is not None:
            progress(len(mine))
    return scores


def score_with_plugin(
    spec: PluginSpec,
    inputs: dict[str, str],
    env: Env,
    anchors: pa.Table,
    candidates: pa.Table,
    scorer_names: list[str],
    batch: int,
    progress: Callable[[int], None] | None = None,
) -> dict[str, np.ndarray]:
    """Every requested scorer's scores of the pool by one plug-in: a LatentWorldModel through
    the built-in latent objectives (the same unroll code), a CandidateScorer as `plugin`."""
    plugin = load_plugin(spec, inputs)
    if spec.kind == "scorer":
        if scorer_names != [PLUGIN_SCORER]:
            raise PluginError(
                f"plug-in '{spec.name}' is a scorer: it makes '{PLUGIN_SCORER}' scores only"
            )
        return {
            PLUGIN_SCORER: score_with_scorer(spec.name, plugin, env, anchors, candidates, progress)
        }
    chosen = [scorers.get(name) for name in scorer_names]
    return scorers.score_with_model(plugin, env, anchors, candidates, chosen, batch, progress)
