# Run the workflow on a SLURM cluster, unchanged, through Snakemake's own executor
# (snakemake-executor-plugin-slurm): every job becomes one sbatch job, submitted from the login
# node by the `snakemake` that plans the DAG.
#
#   snakemake --profile workflow/profiles/slurm results/tables/official_audits.csv
#
# The working directory (results/, logs/, benchmarks/) and the store (`store:` in config.yaml,
# or ARCBENCH_STORE) must be on the filesystem every node mounts: jobs hand artifacts to each
# other through it, and the store's flock is what lets many jobs put objects at once. The
# `device: cuda` rules ask for a GPU themselves (resources `gpu`, from config key `device`), so
# this profile does not name them. See README "Run on SLURM".
executor: slurm
jobs: 100 # sbatch jobs queued or running at once
# A file another node wrote can take a while to appear over NFS/Lustre.
latency-wait: 60
# A job killed by the cluster (preemption, node failure, scancel) is submitted again; its
# half-written outputs are removed first and the store never holds a partial object.
retries: 2
rerun-incomplete: true
keep-going: true
printshellcmds: true
# Jobs carry their threads as --cpus-per-task (the rules' `threads:` come from config `threads:`).
default-resources:
  mem_mb: 4000
  runtime: 60 # minutes
set-resources:
  fetch_checkpoint: {mem_mb: 2000, runtime: 120} # a 10 GB checkpoint over a slow link
  train_encoder: {mem_mb: 8000, runtime: 720}
  train_predictor: {mem_mb: 8000, runtime: 720}
  train_predictor_epochs: {mem_mb: 8000, runtime: 720}
  train_swap_predictor: {mem_mb: 32000, runtime: 2880} # encodes every frame with a ViT-L/g
  score: {mem_mb: 8000, runtime: 240}
  score_plugin: {mem_mb: 8000, runtime: 240}
  reproducibility: {mem_mb: 8000, runtime: 240}
  masking_episodes: {mem_mb: 8000, runtime: 480}
  cadence_episodes: {mem_mb: 16000, runtime: 1440}
  vjepa_masking: {mem_mb: 16000, runtime: 1440}
  gap_episodes: {mem_mb: 8000, runtime: 480}
  planning_diagnosis: {mem_mb: 8000, runtime: 240} # Push-T at paper scale: 55 min on one CPU core
  candidate_costs: {runtime: 240}
