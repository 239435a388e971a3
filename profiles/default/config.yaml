# Snakemake's defaults for this workflow (its "workflow profile", found beside the Snakefile and
# used by every `snakemake` run of it, with or without --profile). Cluster settings live in
# workflow/profiles/slurm.
#
# The greedy job selector: Snakemake's default (ilp) solves an integer program through an
# external solver each time a job ends, which costs more CPU than many of this workflow's jobs
# (docs/performance.md). Both order ready jobs by `priority:` first; which jobs run beside which
# never changes a result's bytes.
scheduler: greedy
