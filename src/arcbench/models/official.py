"""What a released JEPA-WM checkpoint expects of its env: dims, and `DATA_STATS` in model units.

The released predictors were trained on `frameskip` env actions concatenated into one model
action, so their action dim is `frameskip * action_dim` and the released per-env-action
statistics are tiled `frameskip` times. The dims are those of the official envs; this project's
simulators must agree with them (a unit test checks every `Env` class against this table), or a
released checkpoint would be fed the wrong shapes.

Plain Python and numpy on config values (no torch), because the workflow calls it while
building the DAG.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from arcbench.infra.errors import ConfigError

FRAMESKIP = 5
# env -> (env action dim, proprio dim) of the official JEPA-WM envs
OFFICIAL_DIMS: dict[str, tuple[int, int]] = {
    "pusht": (2, 4),
    "metaworld": (4, 4),
    "pointmaze": (2, 4),
    "wall": (2, 2),
}


def _tiled(values: list[float] | None) -> list[float] | None:
    """Per-env-action statistics repeated for each of the `FRAMESKIP` actions of a chunk."""
    return None if values is None else list(values) * FRAMESKIP


def official_arch(official: dict[str, Any], env: str) -> dict[str, Any]:
    """Encoder and predictor architecture of the released model of `env` (config `official:`)."""
    action_dim, proprio_dim = OFFICIAL_DIMS[env]
    encoder = {k: v for k, v in official["encoder"].items() if k != "checkpoint"}
    grid = official["image_size"] // encoder["patch_size"]
    return {
        "encoder": encoder,
        "predictor": {
            **official["predictor"],
            "enc_dim": encoder["embed_dim"],
            "action_dim": FRAMESKIP * action_dim,
            "proprio_dim": proprio_dim,
            "grid": [grid, grid],
        },
        "image_size": official["image_size"],
    }


def official_data_stats(official: dict[str, Any], env: str) -> dict[str, Any]:
    """The released normalisation statistics of `env`, in model-action units.

    A value of the wrong length (say, statistics tiled already, or another env's) is refused
    here, naming the key and both lengths: the model would otherwise broadcast or crash deep in
    a score job. A null value is passed on: the model loader refuses it when the env is scored.
    """
    stats = official["envs"][env]["data_stats"]
    action_dim, proprio_dim = OFFICIAL_DIMS[env]
    for key, dim in (
        ("action_mean", action_dim),
        ("action_std", action_dim),
        ("proprio_mean", proprio_dim),
        ("proprio_std", proprio_dim),
    ):
        if stats[key] is not None and len(stats[key]) != dim:
            raise ConfigError(
                f"config official.envs.{env}.data_stats.{key}: expected {dim} values "
                f"(one per {'env action' if key.startswith('action') else 'proprio'} dim), "
                f"got {len(stats[key])}"
            )
    return {
        "action_mean": _tiled(stats["action_mean"]),
        "action_std": _tiled(stats["action_std"]),
        "proprio_mean": stats["proprio_mean"],
        "proprio_std": stats["proprio_std"],
        "frameskip": FRAMESKIP,
    }


def _per_env_action(
    mean: list[float], std: list[float], frameskip: int
) -> tuple[np.ndarray, np.ndarray]:
    """Model-action ("(f d)" chunk) statistics folded back to one env action: the pooled mean
    and std over the `frameskip` positions of a chunk (equal counts at each position)."""
    m = np.asarray(mean, dtype=float).reshape(frameskip, -1)
    v = np.asarray(std, dtype=float).reshape(frameskip, -1) ** 2
    pooled = m.mean(axis=0)
    return pooled, np.sqrt((v + m**2).mean(axis=0) - pooled**2)


def stats_comparison(
    ours: dict[str, Any], official: dict[str, Any], env: str
) -> list[dict[str, Any]]:
    """Per action and proprio dim of `env`: our offline dataset's mean and std (its
    `stats.json`, in model-action units) beside the released DATA_STATS (config, per env
    action), the mean's offset in released stds and the std ratio. Our collection policies are
    not the release's, so these differ by design; the table says by how much, so that a user of
    the released checkpoints knows how far from their training distribution our pools sit."""
    released = official["envs"][env]["data_stats"]
    action_mean, action_std = _per_env_action(
        ours["action_mean"], ours["action_std"], ours["frameskip"]
    )
    rows = []
    for quantity, mean, std in (
        ("action", action_mean, action_std),
        ("proprio", np.asarray(ours["proprio_mean"]), np.asarray(ours["proprio_std"])),
    ):
        ref_mean = released[f"{quantity}_mean"] or [float("nan")] * len(mean)  # null: unknown
        ref_std = released[f"{quantity}_std"] or [float("nan")] * len(mean)
        for dim in range(len(mean)):
            rows.append(
                {
                    "env": env,
                    "quantity": quantity,
                    "dim": dim,
                    "ours_mean": float(mean[dim]),
                    "ours_std": float(std[dim]),
                    "official_mean": ref_mean[dim],
                    "official_std": ref_std[dim],
                    "mean_offset_in_official_std": (float(mean[dim]) - ref_mean[dim])
                    / ref_std[dim],
                    "std_ratio": float(std[dim]) / ref_std[dim],
                }
            )
    return rows


def released_stats_mismatches(official: dict[str, Any], released: dict[str, Any]) -> list[str]:
    """Where configured `data_stats` differ from a released DATA_STATS table (the layout of
    tests/data/official-data-stats.json: per env its dims and per-dim lists), one line each
    naming the env, key and both values; empty when every configured env carries the release's
    numbers exactly."""
    out = []
    for env, entry in released["envs"].items():
        stats = official["envs"].get(env, {}).get("data_stats")
        if stats is None:
            out.append(f"{env}: no data_stats configured")
            continue
        if (entry["action_dim"], entry["proprio_dim"]) != OFFICIAL_DIMS[env]:
            out.append(
                f"{env}: released dims {entry['action_dim']}/{entry['proprio_dim']}, OFFICIAL_DIMS {OFFICIAL_DIMS[env]}"
            )
        for key in ("action_mean", "action_std", "proprio_mean", "proprio_std"):
            if stats.get(key) != entry[key]:
                out.append(f"{env}.{key}: configured {stats.get(key)}, released {entry[key]}")
    return out
