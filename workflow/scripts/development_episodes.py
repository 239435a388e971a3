"""The development episodes of one env x model: k=1 at the masking budget with the model's
objective and with the simulator oracle (the ceiling), on episode seeds of their own. Model
selection for the end-to-end JEPA reads these and nothing the paper's tables report."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from tqdm import tqdm

from arcbench.envs.registry import make_env
from arcbench.infra.job import job
from arcbench.models.plugins import planning_model
from arcbench.planning.diagnosis import development_variants, run_diagnosis
from arcbench.planning.study import StudySpec, check_disjoint
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    p = snakemake.params
    configure_torch(j.threads, p.settings["device"])
    spec = StudySpec.from_params(p.study)
    check_disjoint(spec.env, spec.seeds, {**p.pool_seeds, **p.other_seeds})
    model = planning_model(snakemake.input, p.settings)  # the model the closed loop plans with
    env = make_env(spec.env, p.env_settings)
    planned = development_variants(spec, p.oracle)
    with tqdm(total=spec.episodes * len(planned), desc=f"{spec.env} development") as bar:
        name, kept = snakemake.wildcards.model, j.resume()
        table = run_diagnosis(
            model, env, spec, planned, spec.episodes, p.seed, name, bar.update, kept
        )
    env.close()
    j.write_bytes(snakemake.output[0], table)
