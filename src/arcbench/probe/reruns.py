"""Re-runs of the exact probe pipeline (selection on val, fit on train, test predictions), one
per seed, compared with the locked evaluation: its stored test score tables and the metrics they
give, at full precision (not the CSV's rounding).

The same seed as the locked evaluation must reproduce it exactly; other seeds show how much the
probe's numbers move with its own randomness, which is reported, never used to re-select.
"""

from __future__ import annotations

from typing import Any

from arcbench.formats import tables
from arcbench.probe import models as probe
from arcbench.probe.pipeline import evaluation, load, selection
from arcbench.probe.repair import method_summary

COMPARED = ("mean_top1_regret", "hit@1")


def rerun_rows(
    entry: dict[str, Any], settings: dict[str, Any], seed: int, locked_seed: int, threads: int
) -> list[dict[str, Any]]:
    """One re-run of one probe domain (`entry`: every split's files and the stored test score
    tables) with `seed`, for the probe and the hard baseline."""
    env = entry["env"]
    train, val, test = (load(entry, n) for n in ("train", "val", "test"))
    costs = {n: tables.read("costs", entry[f"{n}_costs"]) for n in ("train", "val", "test")}
    grid, hard = probe.expand_grid(settings["grid"]), probe.expand_grid(settings["hard"][env])
    chosen = selection(env, grid, hard, train, costs["train"], val, costs["val"], seed, threads)
    out = evaluation(chosen, grid, train, costs["train"], test, seed, threads)
    rows = []
    for method in ("probe", "hard_baseline"):
        again = method_summary(probe.evaluate_scores(test.candidates, out[method], costs["test"]))
        stored = tables.read("scores", entry[method]).column("score").to_numpy()
        locked = method_summary(probe.evaluate_scores(test.candidates, stored, costs["test"]))
        diffs = {k: abs(again[k] - locked[k]) for k in COMPARED}
        rows.append(
            {
                "env": env,
                "seed": seed,
                "method": method,
                "selected": probe.spec_id(chosen["probe" if method == "probe" else "hard"]),
                "same_seed_as_locked": seed == locked_seed,
                **{k: again[k] for k in COMPARED},
                "max_abs_diff": max(diffs.values()),
                "max_abs_score_diff": float(abs(out[method] - stored).max()),
            }
        )
    return rows


def rerun_summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Every re-run, and the largest differences from the locked evaluation (same seed, any)."""
    same = [r for r in rows if r["same_seed_as_locked"]]
    return {
        "reruns": rows,
        "max_abs_diff_same_seed": max(r["max_abs_diff"] for r in same) if same else None,
        "max_abs_score_diff_same_seed": (
            max(r["max_abs_score_diff"] for r in same) if same else None
        ),
        "max_abs_diff_any_seed": max(r["max_abs_diff"] for r in rows),
    }
