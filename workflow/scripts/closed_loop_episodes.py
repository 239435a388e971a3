"""Closed-loop episodes of one env x model (or planning plug-in) x episode seed: the CEM planner
on the frozen world model, the seed's replan intervals k on paired episodes
(arcbench.planning.study); merge_episodes.py joins the seeds."""

from arcbench.infra.job import job, trace_before_imports

trace_before_imports(snakemake)  # first: the imports below would otherwise run twice

from tqdm import tqdm

from arcbench.envs.registry import make_env
from arcbench.models.plugins import planning_model
from arcbench.planning.study import StudySpec, check_disjoint, episode_tables, run_study
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    p = snakemake.params
    configure_torch(j.threads, p.settings["device"])
    whole = StudySpec.from_params(p.study)
    check_disjoint(whole.env, whole.seeds, p.pool_seeds)
    spec = whole.for_seed(int(snakemake.wildcards.seed))
    model = planning_model(snakemake.input, p.settings)  # built-in, or a plug-in
    env = make_env(spec.env, p.env_settings)
    with tqdm(
        total=len(spec.runs()), desc=f"{spec.env} seed {spec.seeds[0]} episodes", mininterval=5.0
    ) as bar:
        done = run_study(model, env, spec, p.seed, bar.update, j.resume())
    env.close()
    table, trajectories = episode_tables(spec.env, snakemake.wildcards.model, done)
    j.write_bytes(snakemake.output.episodes, table)
    j.write_bytes(snakemake.output.trajectories, trajectories)
    wins = sum(d[4].success for d in done)
    print(f"{spec.env}: {len(done)} episodes, {wins} successes")
