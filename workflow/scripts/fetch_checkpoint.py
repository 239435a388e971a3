"""Download one configured checkpoint, verify its SHA-256, store it, record where it came from."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from tqdm import tqdm

from arcbench.infra.fetch import CheckpointEntry, fetch
from arcbench.infra.job import job

with job(snakemake) as j:
    settings = snakemake.params.entry
    entry = CheckpointEntry.from_config(snakemake.wildcards.name, settings)
    bar = tqdm(unit="B", unit_scale=True, desc=entry.name, mininterval=1.0)

    def progress(done: int, total: int | None) -> None:
        bar.total = total
        bar.update(done - bar.n)

    result = fetch(
        entry,
        j.store,
        allow_unpinned=settings["allow_unpinned"],
        retries=settings["retries"],
        backoff=settings["backoff_s"],
        timeout=settings["timeout_s"],
        progress=progress,
    )
    bar.close()
    if not result.pinned:
        print(
            f"UNPINNED checkpoint '{entry.name}': computed sha256 {result.sha256} (pin it in config)"
        )
    j.sources.append(
        {"url": entry.url, "sha256": result.sha256, "pinned": result.pinned, "size": result.size}
    )
    j.adopt(snakemake.output[0], result.sha256)
