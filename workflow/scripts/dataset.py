"""Collect one env's offline dataset and its normalisation statistics."""

import json

from tqdm import tqdm

from arcbench.arrays import npz_bytes
from arcbench.datasets import DatasetSpec, generate, normalisation_stats
from arcbench.envs.registry import make_env
from arcbench.provenance import job

with job(snakemake) as j:
    spec = DatasetSpec(**snakemake.params.spec)
    env = make_env(spec.env, snakemake.params.env_settings)
    with tqdm(total=spec.trajectories, desc=f"{spec.env} trajectories", mininterval=2.0) as bar:
        data = generate(env, spec, snakemake.params.seed, bar.update)
    env.close()
    stats = normalisation_stats(data, env.frameskip)
    j.write_bytes(snakemake.output.data, npz_bytes(data))
    j.write_bytes(
        snakemake.output.stats, (json.dumps(stats, indent=2, sort_keys=True) + "\n").encode()
    )
