"""Simulator drift: the smoke-scale true costs of every env, pinned by digest.

The pools are locked (anchors and candidates cannot change silently), so a moved digest means
the simulators moved: e.g. MuJoCo 4.0.1 changes PointMaze's effective contact margin (0.004 vs
0.002), which moves true costs by up to 1.49 and changes the best candidate on 9 of 128 anchors.
The pin in `environment.lock` keeps us safe; this test is what would catch an upgrade. To re-pin
after a deliberate upgrade: `python tests/pools/test_simulator_drift.py <workdir of a smoke
build>` rewrites the digests with the versions they were made with.
"""

from __future__ import annotations

import hashlib
import json
import sys
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest

from arcbench.formats import tables

PINNED = Path(__file__).resolve().parents[1] / "data" / "cost_digests.json"
SIMULATORS = ("mujoco", "metaworld", "pymunk", "gymnasium", "numpy")
ENVS = ("pointmaze", "wall", "pusht", "metaworld", "umaze", "fourrooms")


def cost_digest(path: Path) -> str:
    """SHA-256 of a costs table's values (ids, true costs and terminals rounded to 1e-9), not of
    its parquet bytes, so a new parquet writer does not count as drift."""
    costs = tables.read("costs", path)
    digest = hashlib.sha256()
    for name in ("anchor_id", "cand_id"):
        digest.update(costs.column(name).to_numpy().astype(np.int64).tobytes())
    digest.update(np.round(costs.column("true_cost").to_numpy(), 9).tobytes())
    digest.update(np.round(tables.list_column(costs, "terminal"), 9).tobytes())
    return digest.hexdigest()


def versions() -> dict[str, str]:
    return {name: metadata.version(name) for name in SIMULATORS}


@pytest.mark.smoke
@pytest.mark.parametrize("env", ENVS)
def test_true_costs_have_not_drifted(smoke, env: str) -> None:
    pinned = json.loads(PINNED.read_text())
    now = cost_digest(smoke.workdir / f"results/candidates/{env}/test/costs.parquet")
    assert now == pinned["digests"][env], (
        f"{env}: the smoke-scale true costs moved (digest {now[:16]} vs pinned "
        f"{pinned['digests'][env][:16]}); pinned with {pinned['versions']}, running {versions()}"
    )


def _repin(work: Path) -> None:
    """Rewrite the pinned digests from a smoke build's working directory."""
    digests = {e: cost_digest(work / f"results/candidates/{e}/test/costs.parquet") for e in ENVS}
    PINNED.write_text(
        json.dumps({"digests": digests, "versions": versions()}, indent=2, sort_keys=True) + "\n"
    )


def test_the_digest_sees_a_cost_move_of_a_micro_unit(tmp_path: Path) -> None:
    def write(cost: float) -> Path:
        path = tmp_path / f"{cost}.parquet"
        path.write_bytes(
            tables.to_bytes(
                "costs",
                {
                    "anchor_id": [0],
                    "cand_id": [0],
                    "terminal": [[0.5, 0.5]],
                    "true_cost": [cost],
                    "success": [False],
                    "useful": [True],
                },
            )
        )
        return path

    assert cost_digest(write(0.25)) == cost_digest(write(0.25 + 1e-12))  # below the rounding
    assert cost_digest(write(0.25)) != cost_digest(write(0.25 + 1e-6))


if __name__ == "__main__":
    _repin(Path(sys.argv[1]))
