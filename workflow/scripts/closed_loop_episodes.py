"""Closed-loop episodes of one env x model (or planning plug-in): the CEM planner on the frozen
world model, every configured replan interval k on paired episodes (arcbench.planning.study)."""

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
    spec = StudySpec.from_params(p.study)
    check_disjoint(spec.env, spec.seeds, p.pool_seeds)
    model = planning_model(snakemake.input, p.settings)  # built-in, or a plug-in
    env = make_env(spec.env, p.env_settings)
    with tqdm(total=len(spec.runs()), desc=f"{spec.env} episodes", mininterval=5.0) as bar:
        done = run_study(model, env, spec, p.seed, bar.update, j.resume())
    env.close()
    table, trajectories = episode_tables(spec.env, snakemake.wildcards.model, done)
    j.write_bytes(snakemake.output.episodes, table)
    j.write_bytes(snakemake.output.trajectories, trajectories)
    wins = sum(d[4].success for d in done)
    print(f"{spec.env}: {len(done)} episodes, {wins} successes")
