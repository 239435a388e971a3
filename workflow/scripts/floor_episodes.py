"""A floor baseline's episodes on one env's study (the masking study, or the development
episodes): no model, no planning, one open-loop action sequence per episode
(arcbench.planning.floors)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import json
from pathlib import Path

from arcbench.envs.registry import make_env
from arcbench.infra.job import job
from arcbench.models.normalisation import Normalisation
from arcbench.planning.floors import run_floor_study
from arcbench.planning.study import StudySpec, episode_tables

with job(snakemake) as j:
    p = snakemake.params
    spec = StudySpec.from_params(p.study)
    norm = Normalisation.from_stats(json.loads(Path(snakemake.input.stats).read_text()), 5)
    env = make_env(spec.env, p.env_settings)
    baseline = snakemake.wildcards.baseline
    done = run_floor_study(baseline, env, spec, norm, p.seed)
    env.close()
    table, trajectories = episode_tables(spec.env, baseline, done)
    j.write_bytes(snakemake.output.episodes, table)
    j.write_bytes(snakemake.output.trajectories, trajectories)
    wins = sum(d[4].success for d in done)
    print(f"{spec.env} {baseline}: {len(done)} episodes, {wins} successes")
