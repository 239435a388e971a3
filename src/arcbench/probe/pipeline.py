"""The probe's steps on workflow files: select on train/val, evaluate on the locked test split.

Kept apart from `arcbench.probe.models` (the models) so that the rule scripts and the re-run audit call
the very same code path; each function reads exactly the files its rule declares.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pyarrow as pa

from arcbench.formats import tables
from arcbench.models import scorers
from arcbench.probe import models as probe


def load(files: Mapping[str, str], split: str) -> probe.Split:
    """A split from its `{split}_anchors`, `{split}_candidates` and `{split}_latent` files (the
    names the probe rules give their inputs)."""
    return probe.load_split(
        tables.read("anchors", files[f"{split}_anchors"]),
        tables.read("candidates", files[f"{split}_candidates"]),
        np.load(files[f"{split}_latent"])["latent"],
    )


def selection(
    env: str,
    grid: list[dict[str, Any]],
    hard_grid: list[dict[str, Any]],
    train: probe.Split,
    train_costs: pa.Table,
    val: probe.Split,
    val_costs: pa.Table,
    seed: int,
    threads: int,
) -> dict[str, Any]:
    """Choose the probe and the hard baseline on `val`; the result and its hash."""
    chosen, probe_val = probe.select(grid, train, train_costs, val, val_costs, seed, threads)
    hard, hard_val = probe.select(hard_grid, train, train_costs, val, val_costs, seed, threads)
    return {
        "env": env,
        "probe": chosen,
        "hard": hard,
        "validation": {"probe": probe_val, "hard": hard_val},
        "selection_sha256": probe.selection_hash(env, chosen, hard),
        "seed": seed,
    }


def evaluation(
    chosen: dict[str, Any],
    grid: list[dict[str, Any]],
    train: probe.Split,
    train_costs: pa.Table,
    test: probe.Split,
    seed: int,
    threads: int,
) -> dict[str, Any]:
    """Test-split predictions of the selected probe, hard baseline and negative control, every
    grid alternative (for the selection audit) and the probe's predicted terminals."""
    fitted = probe.fit(chosen["probe"], train, train_costs, seed, threads)
    hard = probe.fit(chosen["hard"], train, train_costs, seed, threads)
    scores = fitted.scores(test)
    alternatives = {
        probe.spec_id(spec): (
            scores
            if spec == chosen["probe"]
            else probe.fit(spec, train, train_costs, seed, threads).scores(test)
        )
        for spec in grid
    }
    return {
        "probe": scores,
        "hard_baseline": hard.scores(test),
        "context_alignment": probe.context_alignment(test),
        "alternatives": alternatives,
        "terminals": fitted.predicted_terminals(test),
    }


def alternatives_table(candidates: pa.Table, alternatives: dict[str, np.ndarray]) -> bytes:
    """Long table (spec, anchor_id, cand_id, score) of every alternative's test scores."""
    n = candidates.num_rows
    names = sorted(alternatives)
    return tables.to_bytes(
        "alternatives",
        {
            "spec": np.repeat(names, n).tolist(),
            "anchor_id": np.tile(candidates.column("anchor_id").to_numpy(), len(names)),
            "cand_id": np.tile(candidates.column("cand_id").to_numpy(), len(names)),
            "score": np.concatenate([alternatives[k] for k in names]),
        },
    )


def terminals_table(candidates: pa.Table, terminals: np.ndarray) -> bytes:
    """The probe's predicted terminal (x, y) of every test candidate."""
    return tables.to_bytes(
        "terminals",
        {
            "anchor_id": candidates.column("anchor_id").to_numpy(),
            "cand_id": candidates.column("cand_id").to_numpy(),
            "x": terminals[:, 0],
            "y": terminals[:, 1],
        },
    )


PROBE_SCORERS = ("probe", "hard_baseline", "context_alignment")


def score_tables(candidates: pa.Table, out: dict[str, Any], selection_sha: str) -> dict[str, bytes]:
    """The test-split score tables of the probe, the hard baseline and the negative control,
    each naming the selection it came from (its hash stands where a model's predictor would)."""
    source = {
        "name": "probe",
        "source": f"probe selection {selection_sha[:16]} (fitted on train)",
        "predictor_sha256": selection_sha,
        "encoder_sha256": "",
    }
    return {
        name: scorers.score_table(candidates, out[name], scorers.get(name), source)
        for name in PROBE_SCORERS
    }
