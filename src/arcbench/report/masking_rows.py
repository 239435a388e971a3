"""The rows of the closed-loop tables: Table 6 (`masking`) and Figure 5's (`replan_k`), from
the episodes table of each env x model (`results/closed_loop/masking/{env}/{model}/...`)."""

from __future__ import annotations

from typing import Any

from arcbench.audit.attribution import attribution_rows
from arcbench.audit.masking import (
    diagnosis_rows,
    enrichment_rows,
    floor_replan_rows,
    floor_row,
    masking_row,
    replan_rows,
)
from arcbench.formats import tables
from arcbench.report.writers import TexSpec

Entry = dict[str, Any]


def _episodes(entry: Entry) -> Any:
    return tables.read("episodes", entry["episodes"]).to_pandas()


def _run(entry: Entry) -> dict[str, str]:
    """What every closed-loop row says of its run: model, objective and kind (`model`, a
    `control` such as the proprio-only family, or a `floor` baseline)."""
    return {"model": entry["model"], "objective": entry["objective"], "kind": entry["kind"]}


def _floor(entry: Entry) -> bool:
    return entry["kind"] == "floor"


# Table 6's domains in the paper; Wall and MetaWorld rows are beyond it
PAPER_DOMAINS = ("pointmaze", "pusht")
PAPER = "paper domain"


def domain_label(env: str, paper_domains: tuple[str, ...]) -> str:
    """Whether a row's env is one of the paper's domains for that table, or beyond it."""
    return PAPER if env in paper_domains else "beyond the paper"


def masking(entries: list[Entry], settings: dict[str, Any]) -> list[dict[str, Any]]:
    """Table 6: per env x model, k=1 vs k=6 over the paired confirmation episodes."""
    level, resamples, seed = settings["level"], settings["resamples"], settings["seed"]
    return [
        {
            "env": e["env"],
            **_run(e),
            "label": domain_label(e["env"], PAPER_DOMAINS),
            **(
                floor_row(_episodes(e))
                if _floor(e)
                else masking_row(_episodes(e), level, resamples, seed)
            ),
        }
        for e in entries
    ]


def replan_k(entries: list[Entry], settings: dict[str, Any]) -> list[dict[str, Any]]:
    """Figure 5's table: per env x model, the sweep and the confirmation rows."""
    level = settings["level"]
    return [
        {"env": e["env"], **_run(e), **row}
        for e in entries
        for row in (floor_replan_rows if _floor(e) else replan_rows)(_episodes(e), level)
    ]


# the paper's domain for the enrichment (PointMaze); any other env is a row beyond it
ENRICHMENT_DOMAINS = ("pointmaze",)


def enrichment(entries: list[Entry], settings: dict[str, Any]) -> list[dict[str, Any]]:
    """The Mirage enrichment of rescue: per env x model x objective, the splits of the
    confirmation episodes by their first-plan prior regret (primary and sensitivity rows). A
    floor has no first plan, so no row."""
    rows = []
    for e in entries:
        if _floor(e):
            continue
        probe = tables.read("mirage_probe", e["probe"]).to_pandas()
        official = tables.read("mirage_probe", e["official_probe"]).to_pandas()
        label = domain_label(e["env"], ENRICHMENT_DOMAINS)
        for row in enrichment_rows(_episodes(e), probe, settings["level"], official):
            rows.append({"env": e["env"], **_run(e), "label": label, **row})
    return rows


def run_cell(row: dict[str, Any]) -> str:
    """A closed-loop row's run as a table shows it: model and objective, a control or floor
    labelled as such."""
    if row["kind"] == "floor":
        return f"floor: {row['model']}"
    control = "control: " if row["kind"] == "control" else ""
    return f"{control}{row['model']} ({row['objective'].replace('_', ' ')})"


def _cells(row: dict[str, Any]) -> dict[str, str]:
    n = row["pairs"]
    beyond = "" if row["label"] == PAPER else " (beyond the paper)"
    return {
        "domain": f"{row['env']}{beyond}",
        "model": run_cell(row),
        "k1": f"{row['k1_success']}/{n} ({100 * row['k1_rate']:.1f}\\%)",
        "k6": f"{row['k6_success']}/{n} ({100 * row['k6_rate']:.1f}\\%)",
        "delta": f"{row['delta_pp']:+.1f}",
        "ci": f"[{row['ci_low_pp']:.1f}, {row['ci_high_pp']:.1f}]",
        "discordant": f"{row['discordant_k1_only']} / {row['discordant_k6_only']}",
        "p": f"{row['mcnemar_p']:.3g}",
        "queries": "--" if row["kind"] == "floor" else f"{row['query_ratio']:.1f}$\\times$",
    }


MASKING = TexSpec(
    [
        ("domain", "Domain"),
        ("model", "Model"),
        ("k1", "$k=1$ success"),
        ("k6", "$k=6$ success"),
        ("delta", "$\\Delta$ (pp)"),
        ("ci", "95\\% CI (pp)"),
        ("discordant", "Discordant ($k1$-only / reverse)"),
        ("p", "McNemar $p$"),
        ("queries", "Queries $k1/k6$"),
    ],
    "Closed-loop masking: paired episodes (same start, goal and planner noise at every k); only "
    "the replan interval is manipulated; models trained locally in this DAG unless named. "
    "Each model row names its planning objective; the control plans without image input, "
    "and a floor (no model, no planning) has the same success at every $k$.",
    _cells,
)


# each env's official success criterion, beside the final true costs the diagnosis reports
SUCCESS_RULES = {
    "pointmaze": "xy L2 < 0.5 (true cost: xy L2)",
    "wall": "xy L2 < 4.5 px (true cost: xy L2 / 64)",
    "pusht": "agent+block xy L2 < 20 px and angle < pi/9 (true cost: normalised L2)",
    "metaworld": "tcp within 0.05 m of the target (true cost: m to the goal tcp)",
}


def diagnosis(entries: list[Entry], settings: dict[str, Any]) -> list[dict[str, Any]]:
    """The planning diagnosis: per env x model, each objective x budget x k on the same
    episodes."""
    rows = []
    for e in entries:
        if _floor(e):
            frame = _floor_diagnosis(e)
        else:
            frame = tables.read("diagnosis", e["diagnosis"]).to_pandas()
        for row in diagnosis_rows(frame, settings["level"]):
            rule = SUCCESS_RULES[e["env"]]
            run = {"model": e["model"], "kind": e["kind"]}
            rows.append({"env": e["env"], **run, **row, "success_rule": rule})
    return rows


FLOOR_BUDGET = "floor"  # a floor's budget in the diagnosis table: no planner at all


def _floor_diagnosis(entry: Entry) -> Any:
    """A floor's episodes as diagnosis rows (objective: the baseline, budget `floor`, k = 0,
    no planner): the diagnosed episodes only - the first seed's first `first` of the masking
    study, or every development episode."""
    frame = _episodes(entry)
    if "first" in entry:
        first = frame["seed"] == frame["seed"].min()
        frame = frame[first & (frame["episode"] < entry["first"])]
    frame = frame.assign(
        objective=entry["model"], budget=FLOOR_BUDGET, iterations=0, samples=0, elites=0
    )
    return frame


def _objective_cell(row: dict[str, Any]) -> str:
    if row["objective"] == tables.ORACLE_OBJECTIVE:
        return "oracle (simulator)"
    if row["kind"] == "floor":
        return f"floor ({row['objective']})"
    if row["kind"] == "control":
        return f"control {row['model']} ({row['objective']})"
    return f"model ({row['objective']})"


def _diagnosis_cells(row: dict[str, Any]) -> dict[str, str]:
    return {
        "objective": _objective_cell(row),
        "budget": f"{row['budget']} {row['iterations']}x{row['samples']}x{row['elites']}",
        "success": f"{row['successes']}/{row['episodes']}",
        "ci": f"[{100 * row['wilson_low']:.0f}, {100 * row['wilson_high']:.0f}]",
        "cost": f"{row['median_final_cost']:.3g} ({row['min_final_cost']:.3g})",
    }


DIAGNOSIS = TexSpec(
    [
        ("env", "Domain"),
        ("objective", "Objective"),
        ("budget", "CEM budget"),
        ("k", "$k$"),
        ("success", "Success"),
        ("ci", "Wilson 95\\% (\\%)"),
        ("cost", "Final true cost, median (min)"),
    ],
    "Planning diagnosis: the same episodes re-planned with the model's objective or the "
    "simulator oracle, at the masking and the official CEM budgets (a diagnostic: the oracle "
    "executes candidates).",
    _diagnosis_cells,
)


def attribution(entries: list[Entry], settings: dict[str, Any]) -> list[dict[str, Any]]:
    """Which channel plans (arcbench.audit.attribution): per env, every pair of its closed-loop
    runs - models under each objective, the controls, the floors - on their paired k=1
    episodes."""
    by_env: dict[str, list[tuple[str, Any]]] = {}
    for e in entries:
        by_env.setdefault(e["env"], []).append((run_cell(e), _episodes(e)))
    return [
        {**row, "label": domain_label(env, PAPER_DOMAINS)}
        for env, runs in by_env.items()
        for row in attribution_rows(env, runs, settings["level"])
    ]


def _attribution_cells(row: dict[str, Any]) -> dict[str, str]:
    n = row["episodes"]
    return {
        "a_cell": f"{row['a_successes']}/{n}",
        "b_cell": f"{row['b_successes']}/{n}",
        "discordant": f"{row['a_only']} / {row['b_only']}",
        "p": f"{row['mcnemar_p']:.3g}",
    }


ATTRIBUTION = TexSpec(
    [
        ("env", "Domain"),
        ("a", "Run A"),
        ("a_cell", "A success"),
        ("b", "Run B"),
        ("b_cell", "B success"),
        ("discordant", "Discordant (A-only / B-only)"),
        ("p", "McNemar $p$"),
        ("better", "Better (p < 0.05)"),
    ],
    "Which channel plans: every pair of an env's closed-loop runs at $k=1$ on the same episodes "
    "(the latent with and without the proprio term, the proprio-only control without images, "
    "the stand-in, and the floors that do not plan), exact McNemar test on the discordant "
    "episodes.",
    _attribution_cells,
)
