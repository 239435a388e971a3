"""The closed-loop studies' rule params, from the config: the masking study, the cadence audit
and the gap's planners.

Pure Python on purpose (no torch, no simulators): the Snakefile builds these at parse time, and
on a cluster every job parses the Snakefile again (one `snakemake` per SLURM job), so what the
parse imports is paid once per job. Each missing or inconsistent entry is a `ConfigError` that
names its key.
"""

from __future__ import annotations

from typing import Any

from arcbench.formats import tables
from arcbench.infra.errors import ConfigError


def _entry(table: dict[str, Any], key: str, env: str) -> Any:
    """A per-env config entry; a missing one is a `ConfigError` naming the key."""
    if env not in table:
        raise ConfigError(
            f"config key '{key}': expected an entry for closed-loop env '{env}', "
            f"got entries for {sorted(table)}"
        )
    return table[env]


# The floor baselines of the closed loop (arcbench.planning.floors): no model, no planning.
FLOOR_BASELINES = ("zero_action", "random_action")

# A control family plans with an objective of its own, whatever `closed_loop.objective` says:
# the proprio-only control has no latent, only the proprio to compare.
CONTROL_OBJECTIVES = {"proprio_only": "proprio_l2"}


def family_objectives(config: dict[str, Any], family: str) -> list[str]:
    """The objectives one closed-loop family plans with, the primary first: a control's own;
    every objective of `closed_loop.objective` for the `objective_families`; else the first."""
    if family in CONTROL_OBJECTIVES:
        return [CONTROL_OBJECTIVES[family]]
    cl = config["closed_loop"]
    return list(cl["objective"]) if family in cl["objective_families"] else [cl["objective"][0]]


def study_params(config: dict[str, Any], env: str, study: str = "closed_loop") -> dict[str, Any]:
    """One env's closed-loop study at the configured scale, as the rule's plain params:
    `closed_loop` (the masking study: a k sweep on the first seed, a confirmation on the
    others) or `cadence` (the encoder-swap audit: every seed at its `ks`, its own budget).
    Episode lengths are per env (MetaWorld's official route is 100 env steps, the others 30)
    and so are episode counts; an env without its entry is a `ConfigError` naming the key."""
    scale = config["scale"]
    cl, counts = config["closed_loop"], config["scales"][scale][study]
    if study == "closed_loop":
        ks = (counts["sweep_ks"], counts["confirm_ks"])
    else:  # the cadence audit runs the same ks on every seed
        ks = (config["cadence"]["ks"], config["cadence"]["ks"])
    return {
        "env": env,
        "seeds": counts["seeds"],
        "episodes": _entry(counts["episodes"], f"scales.{scale}.{study}.episodes", env),
        "sweep_ks": ks[0],
        "confirm_ks": ks[1],
        "steps": _entry(cl["steps"], "closed_loop.steps", env),
        "objective": cl["objective"][0],
        "planner": counts["planner"],
    }


def gap_params(config: dict[str, Any], study: dict[str, Any], planner: str) -> dict[str, Any]:
    """A planner's spec from the config and the env's masking study (`study_params`): raw CEM
    must run every episode another planner runs (they are paired with it), else a ConfigError
    naming the key."""
    gap, counts = config["gap"], config["scales"][config["scale"]]["gap"]["episodes"]
    key, raw = f"scales.{config['scale']}.gap.episodes", tables.RAW_PLANNER
    if set(counts) != set(gap["planners"]) or raw not in counts:
        raise ConfigError(
            f"config key '{key}': expected an entry for each planner of gap.planners "
            f"{sorted(gap['planners'])} (with '{raw}'), got {sorted(counts)}"
        )
    if any(n > counts[raw] for n in counts.values()):
        raise ConfigError(
            f"config key '{key}': '{raw}' must run at least as many episodes as every other "
            f"planner (they are paired with its), got {counts}"
        )
    return {
        "env": study["env"],
        "planner": planner,
        "weight": float(gap["planners"][planner]),
        "seeds": study["seeds"],
        "episodes": counts[planner],
        "k": gap["k"],
        "steps": study["steps"],
        "objective": study["objective"],
        "cem": study["planner"],
    }
