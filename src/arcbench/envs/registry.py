"""Construct an environment by name; simulator packages are imported only when needed."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from arcbench.envs.base import Env
from arcbench.errors import ConfigError

ENV_NAMES = ("pointmaze", "wall", "pusht", "metaworld", "umaze", "fourrooms")


def make_env(name: str, settings: dict[str, Any], pool_seed: int = 0) -> Env:
    """The env `name`; `pool_seed` picks the FourRooms door layout (other envs ignore it)."""
    if name == "wall":
        from arcbench.envs.wall import WallEnv

        return WallEnv()
    if name == "pointmaze":
        from arcbench.envs.pointmaze import PointMazeEnv

        return PointMazeEnv()
    if name in ("umaze", "fourrooms"):
        from arcbench.envs.grids import GridEnv
        from arcbench.envs.layouts import U_MAZE, four_rooms, parse_layout

        walls = parse_layout(U_MAZE) if name == "umaze" else four_rooms(pool_seed)
        return GridEnv(name, walls, int(settings["grid_k"]))
    if name == "pusht":
        from arcbench.envs.pusht import PushTEnv

        return PushTEnv()
    if name == "metaworld":
        from arcbench.envs.metaworld import MetaWorldEnv

        return MetaWorldEnv(render_size=int(settings.get("image_size", 64)))
    raise ConfigError(f"unknown env '{name}'; expected one of {list(ENV_NAMES)}")


def env_factory(name: str, settings: dict[str, Any]) -> Callable[[int], Env]:
    """`pool_seed -> Env`, building each env once (simulators are expensive to construct)."""
    cache: dict[int, Env] = {}

    def factory(pool_seed: int) -> Env:
        if pool_seed not in cache:
            cache[pool_seed] = make_env(name, settings, pool_seed)
        return cache[pool_seed]

    return factory
