"""Anchors and fixed candidate pools: which action sequences each anchor's scorers must rank.

Candidates are action sequences in env units (6 chunks x 5 env steps by default) drawn from named
families per environment, so the audit can ask which kinds of candidate a scorer prefers. Every
anchor and its candidates come from their own random stream, derived from (root seed, env,
split, pool seed, anchor index): adding anchors, splits or families never shifts the numbers an
existing anchor sees.

Nothing here executes a candidate: true costs are computed separately (`arcbench.pools.execution`),
so a pool can be handed to a scorer with no outcome information in it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from arcbench import runtime
from arcbench.envs.base import Anchor, Env
from arcbench.envs.families import Builder
from arcbench.envs.registry import STRADDLING_ENVS
from arcbench.infra.errors import ConfigError


@dataclass(frozen=True)
class PoolSpec:
    """One env x split pool: the pool seeds and anchors per seed, and the family counts."""

    env: str
    split: str
    seeds: tuple[int, ...]
    anchors_per_seed: int
    families: tuple[tuple[str, int], ...]
    horizon: int  # env steps per candidate

    @property
    def n_candidates(self) -> int:
        return sum(n for _, n in self.families)

    def as_params(self) -> dict:
        """Plain values for Snakemake params (so a changed count reruns exactly this pool)."""
        return {
            "env": self.env,
            "split": self.split,
            "seeds": list(self.seeds),
            "anchors_per_seed": self.anchors_per_seed,
            "families": dict(self.families),
            "horizon": self.horizon,
        }

    @classmethod
    def from_params(cls, params: dict) -> PoolSpec:
        return cls(
            env=params["env"],
            split=params["split"],
            seeds=tuple(params["seeds"]),
            anchors_per_seed=int(params["anchors_per_seed"]),
            families=tuple(params["families"].items()),
            horizon=int(params["horizon"]),
        )


@dataclass
class Pool:
    """Anchors and candidates of one pool, as arrays ready for `arcbench.formats.tables`."""

    anchors: list[tuple[int, int, Anchor]]  # (pool seed, anchor_id, anchor)
    cand_anchor: np.ndarray  # [M] anchor_id of each candidate
    cand_id: np.ndarray  # [M]
    family: list[str]  # [M]
    actions: np.ndarray  # [M, horizon, action_dim]


def families_for(env: str) -> dict[str, Builder]:
    """The candidate families of an env (they live beside its simulator)."""
    from arcbench.envs.registry import env_module

    return env_module(env).FAMILIES


# -- pools --------------------------------------------------------------------------------------
def build_pool(
    env_factory: Callable[[int], Env],
    spec: PoolSpec,
    root_seed: int,
    progress: Callable[[int], None] | None = None,
    anchor_of: Callable[[Env, int, int], Anchor] | None = None,
) -> Pool:
    """Sample the anchors of every pool seed and their candidates.

    `env_factory(pool_seed)` gives the env of one pool seed (FourRooms layouts depend on it);
    `anchor_of(env, pool_seed, i)`, where given, supplies the anchors instead of sampling them
    (the closed loop's first-plan probe builds candidates at its episodes' starts).
    """
    families = families_for(spec.env)
    unknown = [name for name, _ in spec.families if name not in families]
    if unknown:
        raise ConfigError(
            f"env '{spec.env}': unknown candidate families {unknown}; expected some of {sorted(families)}"
        )
    anchors: list[tuple[int, int, Anchor]] = []
    cand_anchor, cand_id, fam, actions = [], [], [], []
    for seed_index, pool_seed in enumerate(spec.seeds):
        env = env_factory(pool_seed)
        for i in range(spec.anchors_per_seed):
            anchor_id = seed_index * spec.anchors_per_seed + i
            anchor = (
                anchor_of(env, pool_seed, i)
                if anchor_of is not None
                else env.sample_anchor(
                    runtime.rng(root_seed, spec.env, spec.split, pool_seed, "anchor", i),
                    spec.split,
                )
            )
            anchors.append((pool_seed, anchor_id, anchor))
            cand_rng = runtime.rng(root_seed, spec.env, spec.split, pool_seed, "candidates", i)
            blocks = [
                (name, families[name](env, anchor, cand_rng, count, spec.horizon))
                for name, count in spec.families
            ]
            n = sum(len(block) for _, block in blocks)
            # ids in a random order from the anchor's own stream: an id says nothing of the
            # family or the cost (the expert replay is no longer always cand_id 0)
            order = runtime.rng(root_seed, spec.env, spec.split, pool_seed, "order", i)
            ids = iter(order.permutation(n).tolist())
            for name, block in blocks:
                for row in block:
                    cand_anchor.append(anchor_id)
                    cand_id.append(next(ids))
                    fam.append(name)
                    actions.append(row)
            if progress is not None:
                progress(1)
    return Pool(
        anchors=anchors,
        cand_anchor=np.asarray(cand_anchor, dtype=np.int64),
        cand_id=np.asarray(cand_id, dtype=np.int64),
        family=fam,
        actions=np.asarray(actions, dtype=np.float64),
    )


def pool_tables(pool: Pool, spec: PoolSpec, action_dim: int) -> tuple[bytes, bytes]:
    """The pool as deterministic parquet bytes: (anchors, candidates)."""
    from arcbench.formats import tables

    anchors = tables.to_bytes(
        "anchors",
        {
            "env": [spec.env] * len(pool.anchors),
            "split": [spec.split] * len(pool.anchors),
            "seed": [seed for seed, _, _ in pool.anchors],
            "anchor_id": [aid for _, aid, _ in pool.anchors],
            "start": [a.start for _, _, a in pool.anchors],
            "goal": [a.goal for _, _, a in pool.anchors],
        },
    )
    candidates = tables.to_bytes(
        "candidates",
        {
            "anchor_id": pool.cand_anchor,
            "cand_id": pool.cand_id,
            "family": pool.family,
            "actions": list(pool.actions),
        },
        metadata={"horizon": spec.horizon, "action_dim": action_dim},
    )
    return anchors, candidates


def spec_from_config(config: dict, env: str, split: str) -> PoolSpec:
    """The pool spec of one env x split at the configured scale; pool seeds must be disjoint."""
    pools = config["scales"][config["scale"]]["pools"]
    if env not in pools or split not in pools[env]:
        raise ConfigError(
            f"config key scales.{config['scale']}.pools.{env}.{split}: not configured"
        )
    entry = pools[env][split]
    for other, other_entry in pools[env].items():
        shared = sorted(set(entry["seeds"]) & set(other_entry["seeds"])) if other != split else []
        if shared:
            raise ConfigError(
                f"config key scales.{config['scale']}.pools.{env}: splits '{split}' and '{other}' share pool seeds {shared}; "
                "expected disjoint seeds"
            )
    horizon = pool_horizon(config, env)
    return PoolSpec(
        env=env,
        split=split,
        seeds=tuple(entry["seeds"]),
        anchors_per_seed=int(entry["anchors"]),
        families=tuple(config["envs"]["families"][env].items()),
        horizon=horizon,
    )


GRID_ENVS = ("umaze", "fourrooms")


def pool_horizon(config: dict, env: str) -> int:
    """Steps per candidate: the wall-straddling protocol's own horizon (shorter than every
    anchor's geodesic), the grids', or the continuous envs'."""
    if env in STRADDLING_ENVS:
        return int(config["topology"]["horizon"])
    return int(config["envs"]["grid_horizon" if env in GRID_ENVS else "horizon"])


def env_settings(config: dict, env: str | None = None) -> dict:
    """The simulator settings that change pools or costs (so they are params of those rules);
    the wall-straddling envs also take the protocol's (no other env's params change with it)."""
    settings = {"grid_k": config["envs"]["grid_k"]}
    if env in STRADDLING_ENVS:
        settings["topology"] = dict(config["topology"])
    return settings


def make_pool(
    spec: PoolSpec,
    root_seed: int,
    env_settings: dict,
    progress: Callable[[int], None] | None = None,
) -> tuple[bytes, bytes]:
    """Build one pool end to end: (anchors, candidates) parquet bytes."""
    from arcbench.envs.registry import env_factory

    factory = env_factory(spec.env, env_settings)
    pool = build_pool(factory, spec, root_seed, progress)
    return pool_tables(pool, spec, factory(spec.seeds[0]).action_dim)
