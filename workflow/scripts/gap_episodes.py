"""One planner's episodes of the closed-loop gap: the action-only probe (one per plan length,
fitted on the train prefixes) in the CEM loop, pure or mixed, or raw CEM
(arcbench.planning.gap)."""

from arcbench.infra.job import job, trace_before_imports

trace_before_imports(snakemake)  # first: the imports below would otherwise run twice

import numpy as np
from tqdm import tqdm

from arcbench.envs.registry import make_env
from arcbench.models.world_model import load_world_model
from arcbench.planning.action_probe import fit_probes
from arcbench.planning.gap import GapSpec, gap_tables, run_gap
from arcbench.planning.study import check_disjoint
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    p = snakemake.params
    configure_torch(j.threads, p.settings["device"])
    spec = GapSpec.from_params(p.gap)
    check_disjoint(spec.env, spec.seeds, p.pool_seeds)
    probes = fit_probes(dict(np.load(snakemake.input.probe)), p.probe, p.seed, j.threads)
    model = load_world_model(
        snakemake.input.encoder,
        snakemake.input.predictor,
        p.settings["official"],
        p.settings["device"],
    )
    env = make_env(spec.env, p.env_settings)
    total = len(spec.seeds) * spec.episodes
    with tqdm(total=total, desc=f"{spec.env} {spec.planner} episodes", mininterval=5.0) as bar:
        done, agreements = run_gap(model, env, spec, probes, p.seed, bar.update, j.resume())
    env.close()
    table, trajectories = gap_tables(spec, snakemake.wildcards.model, done, agreements)
    j.write_bytes(snakemake.output.episodes, table)
    j.write_bytes(snakemake.output.trajectories, trajectories)
    print(f"{spec.env} {spec.planner}: {sum(d[4].success for d in done)}/{len(done)} successes")
