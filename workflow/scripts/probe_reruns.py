"""Re-runs of the exact probe pipeline, one per seed, compared with the locked evaluation
(arcbench.probe.reruns)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.infra.job import job
from arcbench.probe.reruns import rerun_rows, rerun_summary

with job(snakemake) as j:
    p = snakemake.params
    rows = [
        row
        for entry in p.entries
        for seed in p.seeds
        for row in rerun_rows(entry, p.probe, seed, p.locked_seed, j.threads)
    ]
    j.write_json(snakemake.output[0], rerun_summary(rows))
