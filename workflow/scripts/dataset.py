"""Collect one env's offline dataset and its normalisation statistics."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from tqdm import tqdm

from arcbench.envs.registry import make_env
from arcbench.formats.arrays import npz_bytes
from arcbench.infra.job import job
from arcbench.pools.datasets import DatasetSpec, generate, normalisation_stats

with job(snakemake) as j:
    spec = DatasetSpec(**snakemake.params.spec)
    env = make_env(spec.env, snakemake.params.env_settings)
    with tqdm(total=spec.trajectories, desc=f"{spec.env} trajectories", mininterval=2.0) as bar:
        data = generate(env, spec, snakemake.params.seed, bar.update)
    env.close()
    stats = normalisation_stats(data, env.frameskip)
    j.write_bytes(snakemake.output.data, npz_bytes(data))
    j.write_json(snakemake.output.stats, stats)
