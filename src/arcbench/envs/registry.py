"""Environments by name. Each env's simulator code lives in one module (with its candidate
families and a `make(settings, pool_seed)` constructor), imported only when that env is used.

`ENV_MODULES` is also what the code fingerprint of a per-env job adds to its script's imports,
so an edit to one simulator reruns that env's jobs only.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from types import ModuleType
from typing import Any

from arcbench.envs.base import Env
from arcbench.infra.errors import ConfigError

ENV_MODULES = {
    "pointmaze": "arcbench.envs.pointmaze",
    "wall": "arcbench.envs.wall",
    "pusht": "arcbench.envs.pusht",
    "metaworld": "arcbench.envs.metaworld",
    "umaze": "arcbench.envs.grids",
    "fourrooms": "arcbench.envs.grids",
    "umaze_straddle": "arcbench.envs.grids",  # the wall-straddling topology-stress protocol
    "fourrooms_straddle": "arcbench.envs.grids",
}


# The topology stress: each grid layout under two anchor protocols, the wall-straddling one an
# env of its own (arcbench.envs.grids says why)
STRADDLE_SUFFIX = "_straddle"
UNIFORM, WALL_STRADDLING = "uniform", "wall_straddling"
STRADDLING_ENVS = tuple(name for name in ENV_MODULES if name.endswith(STRADDLE_SUFFIX))


def topology_protocol(name: str) -> tuple[str, str]:
    """`umaze_straddle` -> ("umaze", "wall_straddling"); `umaze` -> ("umaze", "uniform")."""
    if name in STRADDLING_ENVS:
        return name.removesuffix(STRADDLE_SUFFIX), WALL_STRADDLING
    return name, UNIFORM


def env_module(name: str) -> ModuleType:
    if name not in ENV_MODULES:
        raise ConfigError(f"unknown env '{name}'; expected one of {list(ENV_MODULES)}")
    return importlib.import_module(ENV_MODULES[name])


def make_env(name: str, settings: dict[str, Any], pool_seed: int = 0) -> Env:
    """The env `name`; `pool_seed` picks the FourRooms door layout (other envs ignore it)."""
    return env_module(name).make({**settings, "env": name}, pool_seed)


def env_factory(name: str, settings: dict[str, Any]) -> Callable[[int], Env]:
    """`pool_seed -> Env`, building each env once (simulators are expensive to construct)."""
    cache: dict[int, Env] = {}

    def factory(pool_seed: int) -> Env:
        if pool_seed not in cache:
            cache[pool_seed] = make_env(name, settings, pool_seed)
        return cache[pool_seed]

    return factory
