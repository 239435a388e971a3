# ARC-Bench configuration. Validated against workflow/schemas/config.schema.yaml before any job
# runs; every key is documented there and in README.md.

# Which counts to use: smoke (tests, minutes), default (a 2-core laptop), paper (the paper's counts).
scale: default
# Where the world models come from: local (trained in the DAG, offline) or official (released
# checkpoints fetched from `checkpoints:` below, SHA-256 verified).
models: local
device: cpu
seed: 0
# The content-addressed artifact store (ARCBENCH_STORE overrides).
store: .arcbench/store
# Threads per heavy rule; part of every result (floating-point reductions depend on it).
threads:
  fetch: 1
# Refuse to download a checkpoint without a pinned sha256 unless this is true; the computed hash
# is then recorded in the run record and printed.
allow_unpinned: false
fetch:
  retries: 4
  backoff_s: 0.5
  timeout_s: 60
# The official release (../shared/reference/official-jepa-wms.md, section 1). Only the MetaWorld
# file has a published SHA-256 (its Hugging Face LFS pointer), pinned against that URL; the
# others have none published and stay null until a verified download is pinned here.
checkpoints:
  jepa_wm_pusht:
    url: https://dl.fbaipublicfiles.com/jepa-wms/pt_jepa-wm.pth.tar
    sha256: null
  jepa_wm_pointmaze:
    url: https://dl.fbaipublicfiles.com/jepa-wms/mz_jepa-wm.pth.tar
    sha256: null
  jepa_wm_wall:
    url: https://dl.fbaipublicfiles.com/jepa-wms/wall_jepa-wm.pth.tar
    sha256: null
  jepa_wm_metaworld:
    url: https://huggingface.co/facebook/jepa-wms/resolve/main/jepa_wm_metaworld.pth.tar
    sha256: c3297772c7af4e84c28bd0c0937e22398a888848305014bb3ab3f1508a310bd8
    size: 211687551
  dinov2_vits14:
    url: https://dl.fbaipublicfiles.com/dinov2/dinov2_vits14/dinov2_vits14_pretrain.pth
    sha256: null
