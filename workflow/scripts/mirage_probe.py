"""The first-plan Mirage probe of one env x model's closed-loop episodes: fixed candidates at
each episode's start, executed for true costs and ranked by the model (a diagnostic;
arcbench.planning.mirage)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.envs.registry import env_factory
from arcbench.infra.job import job
from arcbench.models.plugins import planning_model
from arcbench.planning.mirage import first_plan_probe
from arcbench.planning.study import StudySpec
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    p = snakemake.params
    configure_torch(j.threads, p.settings["device"])
    model = planning_model(snakemake.input, p.settings)  # the model the closed loop plans with
    spec = StudySpec.from_params(p.study)
    factory = env_factory(spec.env, p.env_settings)
    table, official = first_plan_probe(
        model, factory, spec, p.pool, p.seed, snakemake.wildcards.model, p.settings["batch"]
    )
    for seed in spec.seeds:  # release the renderers (the factory built one env per seed)
        factory(seed).close()
    j.write_bytes(snakemake.output.probe, table)
    j.write_bytes(snakemake.output.official, official)
