"""Re-score every stored table with the same checkpoint and settings; record the differences."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import numpy as np

from arcbench.envs.registry import make_env
from arcbench.formats import tables
from arcbench.infra.job import job
from arcbench.models import scorers
from arcbench.models.world_model import load_world_model
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    configure_torch(j.threads, snakemake.params.device)
    report = []
    for entry in snakemake.params.tables:
        settings = entry["settings"]
        stored = tables.read("scores", entry["scores"])
        anchors = tables.read("anchors", entry["anchors"])
        candidates = tables.read("candidates", entry["candidates"])
        model = load_world_model(
            entry["encoder"], entry["predictor"], settings["official"], settings["device"]
        )
        env = make_env(entry["env"], snakemake.params.env_settings)
        scorer = scorers.get(entry["scorer"])
        again = scorers.score_with_model(
            model, env, anchors, candidates, [scorer], settings["batch"]
        )[scorer.name]
        env.close()
        diff = float(np.abs(again - stored.column("score").to_numpy()).max())
        report.append({"scores": entry["scores"], "max_abs_diff": diff, "identical": diff == 0.0})
        print(f"{entry['scores']}: max abs difference {diff}")
    summary = {"tables": report, "all_identical": all(r["identical"] for r in report)}
    j.write_json(snakemake.output[0], summary)
    if not summary["all_identical"]:
        raise SystemExit(
            "re-scoring did not reproduce the stored score tables; see the report above"
        )
