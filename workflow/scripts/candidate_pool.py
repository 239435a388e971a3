"""Sample one env x split pool (anchors and candidates); check the test split against its lock."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from tqdm import tqdm

from arcbench.infra.job import job
from arcbench.pools import locks
from arcbench.pools.candidates import PoolSpec, make_pool

with job(snakemake) as j:
    spec = PoolSpec.from_params(snakemake.params.spec)
    with tqdm(
        total=len(spec.seeds) * spec.anchors_per_seed,
        desc=f"{spec.env}/{spec.split} anchors",
        mininterval=2.0,
    ) as bar:
        anchors, candidates = make_pool(
            spec, snakemake.params.seed, snakemake.params.env_settings, bar.update
        )
    if spec.split == locks.LOCKED_SPLIT:
        lock = snakemake.params.lock
        hashes = locks.check(lock["dir"], lock["scale"], spec.env, anchors, candidates)
        print(f"test split matches its lock: {hashes}")
    j.write_bytes(snakemake.output.anchors, anchors)
    j.write_bytes(snakemake.output.candidates, candidates)
