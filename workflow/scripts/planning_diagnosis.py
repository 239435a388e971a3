"""The planning diagnosis of one env x model: the first seed's episodes re-planned with the
model's objective or the simulator oracle, at the masking and the official CEM budgets (a
diagnostic; arcbench.planning.diagnosis)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from tqdm import tqdm

from arcbench.envs.registry import make_env
from arcbench.infra.job import job
from arcbench.models.plugins import planning_model
from arcbench.planning.cem import CEMConfig
from arcbench.planning.diagnosis import run_diagnosis, variants
from arcbench.planning.study import StudySpec
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    p = snakemake.params
    configure_torch(j.threads, p.settings["device"])
    spec = StudySpec.from_params(p.study)
    official = CEMConfig(**p.diagnosis["planner"])
    model = planning_model(snakemake.input, p.settings)  # the model the closed loop plans with
    env = make_env(spec.env, p.env_settings)
    n = p.diagnosis["episodes"]
    planned = variants(spec, official, p.oracle)
    with tqdm(total=n * len(planned), desc=f"{spec.env} diagnosis", mininterval=5.0) as bar:
        name, kept = snakemake.wildcards.model, j.resume()
        table = run_diagnosis(model, env, spec, planned, n, p.seed, name, bar.update, kept)
    env.close()
    j.write_bytes(snakemake.output[0], table)
