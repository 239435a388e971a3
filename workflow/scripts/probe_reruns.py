"""Re-runs of the exact probe pipeline (selection on val, fit on train, test predictions), one
per seed, compared with the locked evaluation: its stored test score tables and the metrics
they give (full precision, not the CSV's rounding)."""

import json

from arcbench import probe, tables
from arcbench.probe_pipeline import evaluation, load, selection
from arcbench.provenance import job
from arcbench.repair import method_summary

with job(snakemake) as j:
    p = snakemake.params.probe
    report = []
    for entry in snakemake.params.entries:
        env = entry["env"]
        train, val, test = (load(entry, n) for n in ("train", "val", "test"))
        costs = {n: tables.read("costs", entry[f"{n}_costs"]) for n in ("train", "val", "test")}
        grid, hard = probe.expand_grid(p["grid"]), probe.expand_grid(p["hard"][env])
        for seed in snakemake.params.seeds:
            chosen = selection(
                env, grid, hard, train, costs["train"], val, costs["val"], seed, snakemake.threads
            )
            out = evaluation(chosen, grid, train, costs["train"], test, seed, snakemake.threads)
            for method in ("probe", "hard_baseline"):
                per = probe.evaluate_scores(test.candidates, out[method], costs["test"])
                again = method_summary(per)
                stored = tables.read("scores", entry[method]).column("score").to_numpy()
                locked = method_summary(
                    probe.evaluate_scores(test.candidates, stored, costs["test"])
                )
                diffs = {k: abs(again[k] - locked[k]) for k in ("mean_top1_regret", "hit@1")}
                report.append(
                    {
                        "env": env,
                        "seed": seed,
                        "method": method,
                        "selected": probe.spec_id(chosen["probe" if method == "probe" else "hard"]),
                        "same_seed_as_locked": seed == snakemake.params.locked_seed,
                        **{f"{k}": again[k] for k in diffs},
                        "max_abs_diff": max(diffs.values()),
                        "max_abs_score_diff": float(abs(out[method] - stored).max()),
                    }
                )
    same = [r for r in report if r["same_seed_as_locked"]]
    summary = {
        "reruns": report,
        "max_abs_diff_same_seed": max(r["max_abs_diff"] for r in same) if same else None,
        "max_abs_score_diff_same_seed": max(r["max_abs_score_diff"] for r in same)
        if same
        else None,
        "max_abs_diff_any_seed": max(r["max_abs_diff"] for r in report),
    }
    j.write_bytes(
        snakemake.output[0], (json.dumps(summary, indent=2, sort_keys=True) + "\n").encode()
    )
