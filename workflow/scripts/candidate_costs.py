"""Execute every candidate of a pool in the simulator: terminal states, true costs, success."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from tqdm import tqdm

from arcbench.envs.registry import env_factory
from arcbench.formats import tables
from arcbench.infra.job import job
from arcbench.pools.execution import execute_pool

with job(snakemake) as j:
    anchors = tables.read("anchors", snakemake.input.anchors)
    candidates = tables.read("candidates", snakemake.input.candidates)
    env_name = snakemake.wildcards.env
    factory = env_factory(env_name, snakemake.params.env_settings)
    with tqdm(
        total=candidates.num_rows, desc=f"{env_name} candidates executed", mininterval=2.0
    ) as bar:
        costs = execute_pool(
            factory,
            anchors,
            candidates,
            snakemake.params.tau,
            progress=bar.update,
            workers=j.threads,
        )
    j.write_bytes(snakemake.output[0], costs)
