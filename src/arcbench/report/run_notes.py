"""What this run's scale put behind each report page: one sentence per page, stated before the
paper's caption, so that a page built at smoke scale never reads as the paper's counts (Table 6's
caption says "three seeds x 48 paired episodes"; a smoke run has two seeds of one).

Everything comes from the resolved config (the scale's counts, the envs, the models), so the
note is known when the DAG is built and changes exactly when the counts do.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

Config = dict[str, Any]


def _pools(config: Config, envs: list[str], split: str = "test") -> str:
    """'pusht 100 x 2 seeds, ...': anchors per pool seed and pool seeds, per env."""
    pools = config["scales"][config["scale"]]["pools"]
    cells = []
    for env in envs:
        pool = pools.get(env, {}).get(split)
        if pool:
            seeds = len(pool["seeds"])
            cells.append(f"{env} {pool['anchors']} x {seeds} seed{'s' if seeds > 1 else ''}")
    families = config["envs"]["families"]
    per = {env: sum(families[env].values()) for env in envs if env in families}
    sizes = sorted(set(per.values()))
    cands = f"{sizes[0]}" if len(sizes) == 1 else "/".join(str(per[e]) for e in per)
    return f"{split} anchors {', '.join(cells)}; {cands} candidates per anchor"


def _models(config: Config) -> str:
    if config["models"] == "official":
        return "the released checkpoints"
    return "models trained in this DAG"


def _planner(planner: dict[str, int]) -> str:
    return (
        f"CEM {planner['iterations']} x {planner['samples']} x {planner['elites']}, horizon "
        f"{planner['horizon']}"
    )


def _closed_loop(config: Config) -> str:
    counts = config["scales"][config["scale"]]["closed_loop"]
    seeds, episodes = counts["seeds"], counts["episodes"]
    envs = config["closed_loop"]["envs"]
    per_env = ", ".join(f"{env} {episodes[env]}" for env in envs)
    families = (
        ", ".join(config["closed_loop"]["local_families"])
        if config["models"] == "local"
        else "the released models"
    )
    return (
        f"{len(seeds)} seeds x paired episodes per seed ({per_env}) at k = "
        f"{' vs '.join(str(k) for k in counts['confirm_ks'])}; the k sweep "
        f"({', '.join(str(k) for k in counts['sweep_ks'])}) on seed {seeds[0]}; "
        f"{_planner(counts['planner'])}; families: {families}; objectives: "
        f"{', '.join(config['closed_loop']['objective'])} (the first primary)"
    )


def _diagnosis(config: Config) -> str:
    counts = config["scales"][config["scale"]]["closed_loop"]
    diagnosis = counts["diagnosis"]
    return (
        f"{diagnosis['episodes']} episodes per env, at the masking budget "
        f"({_planner(counts['planner'])}) and the official one ({_planner(diagnosis['planner'])})"
    )


def _gap(config: Config) -> str:
    scale = config["scales"][config["scale"]]
    seeds = len(scale["closed_loop"]["seeds"])
    per = ", ".join(f"{name} {n}" for name, n in scale["gap"]["episodes"].items())
    return f"episodes per closed-loop seed ({per}) x {seeds} seeds on {', '.join(config['gap']['envs'])}"


def _cadence(config: Config) -> str:
    counts = config["scales"][config["scale"]]["cadence"]
    per = ", ".join(f"{env} {n}" for env, n in counts["episodes"].items())
    return (
        f"{len(counts['seeds'])} seeds x episodes per seed ({per}) at k = "
        f"{' vs '.join(str(k) for k in config['cadence']['ks'])}; {_planner(counts['planner'])}"
    )


def _scored(config: Config) -> str:
    return f"{_pools(config, config['scoring']['envs'])}; {_models(config)}"


def _probe(config: Config) -> str:
    envs = [
        env for env in ("pointmaze", "wall") if env in config["scales"][config["scale"]]["pools"]
    ]
    return f"{_pools(config, envs)}; selected on the val split, {_models(config)}"


def _topology(config: Config) -> str:
    envs = ["umaze", "fourrooms", "umaze_straddle", "fourrooms_straddle"]
    return _pools(config, envs)


def _swap(config: Config) -> str:
    return f"{_pools(config, ['pusht', 'metaworld'])}; predictors trained in this DAG"


NOTES: dict[str, Callable[[Config], str]] = {
    "official_audits": _scored,
    "figure_official_audits": _scored,
    "maze_mirage": lambda c: f"{_pools(c, ['pointmaze', 'wall'])}; {_models(c)}",
    "vjepa_encoder_swap": _swap,
    "family_decomposition": _swap,
    "figure_vjepa_mirage_examples": _swap,
    "repair": _probe,
    "topology_stress": _topology,
    "figure_topology_stress": _topology,
    "cem_budget": _scored,
    "figure_cem_budget": _scored,
    "closed_loop_gap": _gap,
    "masking": _closed_loop,
    "replan_k": _closed_loop,
    "figure_replan_k": _closed_loop,
    "mirage_enrichment": _closed_loop,
    "channel_attribution": _closed_loop,
    "planning_diagnosis": _diagnosis,
    "figure_masking_example": _closed_loop,
    "vjepa_masking": _cadence,
    "figure_vjepa_replan_k": _cadence,
    "undertraining": lambda c: (
        f"{_pools(c, ['pusht', 'metaworld'])}; predictors trained in this DAG; held-out loss "
        f"on {c['scales'][c['scale']]['training']['heldout_trajectories']} development "
        "trajectories per env"
    ),
    "cost_definition_sensitivity": _scored,
    "data_stats_comparison": lambda c: "the offline datasets of this scale",
    "plugin_audits": _scored,
    "paper_comparison": lambda c: f"{_models(c)}; every count as on the other pages",
    "summary": lambda c: f"{_models(c)}; every count as on the other pages",
}


def run_note(page: str, config: Config) -> str:
    """'This run (<scale> scale): ...' for a report page (`arcbench.report.sections` names)."""
    if page not in NOTES:
        raise KeyError(f"report page '{page}' has no run note; expected one of {sorted(NOTES)}")
    return f"This run ({config['scale']} scale): {NOTES[page](config)}."
