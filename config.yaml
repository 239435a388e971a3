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
# Run the untraced jobs of a local run in one warm interpreter that forks each of them
# (arcbench.infra.jobserver): the same script, inputs and threads, so the same bytes, without a
# fresh interpreter's imports per job. Traced jobs and SLURM jobs start as before. Not a result
# key: it is left out of the config's stamp, like `store`.
job_server: true
# Threads per heavy rule; part of every result (floating-point reductions depend on it).
threads:
  fetch: 1
  datasets: 1
  candidates: 1
  # forked workers (arcbench.pools.execution; the bytes do not depend on how many). One: a
  # two-worker job waits for both cores, so the main job's MetaWorld costs sat behind its
  # predictor's training on the critical path; on one core it runs beside the training.
  costs: 1
  # Training on 1 thread, two jobs side by side: at these widths a second torch thread gives
  # 1.38x (predictor step 0.687 -> 0.498 s) and two 1-thread jobs together 1.31x the steps/s of
  # one 2-thread job (encoder 1.33x) in isolation; in the main job, where they share memory
  # bandwidth, the four training jobs took 688 s two at a time vs 730 s one at a time (2026-12-16).
  train: 1
  # Scoring runs under strace for the leakage audit; under ptrace, torch's thread-pool
  # synchronisation (futex) slows a 2-thread job ~8x (measured 14 vs 115 candidates/s), one
  # thread is unaffected (78/s). So score jobs use one thread each and run side by side.
  score: 1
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
  # The V-JEPA encoders of the encoder swap (arcbench.models.vjepa loads their `encoder`
  # entry); only the encoders are released, and no hash is published for them.
  vjepa1_vitl16:
    url: https://dl.fbaipublicfiles.com/jepa/vitl16/vitl16.pth.tar
    sha256: null
  vjepa2_vitl16:
    url: https://dl.fbaipublicfiles.com/vjepa2/vitl.pt
    sha256: null
  vjepa2_vitg16:
    url: https://dl.fbaipublicfiles.com/vjepa2/vitg.pt
    sha256: null

# Local stand-in world models (models: local), trained in the DAG on the offline datasets.
local_models:
  variant: dinov2 # the image-encoder (DINOv2-role) backbone
  encoder: {patch_size: 8, embed_dim: 96, depth: 4, num_heads: 4, mlp_ratio: 4.0}
  predictor: {pred_dim: 64, proprio_emb_dim: 16, depth: 2, num_heads: 4, mlp_ratio: 4.0}
  encoder_lr: 0.0015
  encoder_batch: 64
  # once, or per env: MetaWorld's 12 epochs at 0.003 reach a lower held-out loss on development
  # data than its former 20 at 0.001, in 60% of the steps (docs/methods/undertraining.md)
  predictor_lr: {pointmaze: 0.001, wall: 0.001, pusht: 0.001, metaworld: 0.003}
  predictor_batch: 32
  hist: 3 # frames of context in predictor training (num_hist)
  rollout_steps: 2 # JEPA-WM's multi-step rollout loss
# The end-to-end JEPA in LeWorldModel's recipe (model `lewm`, arcbench.models.lewm; docs/lewm.md):
# encoder, BatchNorm projector and predictor trained together from pixels with next-embedding
# MSE plus SIGReg, on a dataset of its own (scales.*.lewm.datasets). Sizes and budget were chosen
# on training loss, held-out prediction error and k=1 success on the development episodes
# (`dev`, seeds disjoint from every pool and closed-loop seed), never on a reported table.
lewm:
  arch: {channels: [16, 32, 64, 64], hidden: 256, latent: 32, pred_hidden: 256, pred_depth: 3, history: 1}
  batch: 64
  lr: 0.001
  rollout_steps: 3 # the predictor unrolled on its own outputs for this many chunks in training
  sigreg: {weight: 0.09, projections: 256, knots: 17} # LeWM's released weight; its 17 knots
  val_fraction: 0.05 # the dataset's last trajectories, held out for the prediction errors
  dev_seed: 300 # the development episodes' seed (model selection only; disjoint from every other)
# Which pools are scored, by which latent objectives (all deployable).
scoring:
  envs: [pusht, metaworld, pointmaze, wall]
  splits: [test]
  scorers: [official_l2, l1, repr_sim, visual_l2] # visual_l2: official_l2 at alpha 0
  batch: 32 # candidates per unroll: measured fastest on 2 cores (the intermediates stay in cache)
  alpha: 0.1 # proprio weight of the objectives, as every released sim config
  ctxt_window: 2
# The cost-definition sensitivity (results/tables/cost_definition_sensitivity.csv): Table 2
# under the official evaluation's true cost (arcbench.audit.cost_definitions) beside ours. An
# anchor is useful under it when its official costs spread past useful_tau, envs.useful_tau
# converted to the official units: PointMaze the same (world units), Wall x 64 (pixels), Push-T
# x 512 (pixels), MetaWorld the same (metres).
cost_sensitivity:
  useful_tau: {pointmaze: 0.05, wall: 0.64, pusht: 5.12, metaworld: 0.005}
# Audit summaries: percentile bootstrap over anchors.
audits:
  level: 0.95
  resamples: 10000
# The localizability probe (Table 4): grids of every choice, all made on `val`; `test` is
# evaluated once per selection. Hard baselines per env: refit linear dynamics (PointMaze), ridge
# on absolute latent differences (Wall). Re-runs of the exact pipeline, one per seed.
probe:
  envs: [pointmaze, wall]
  grid:
    extra_trees: {n_estimators: [100], min_samples_leaf: [1, 5]}
    knn: {k: [1, 3, 5, 10]}
  hard:
    pointmaze: {linear_dynamics: {}}
    wall: {latent_ridge: {alpha: [0.1, 1.0, 10.0, 100.0]}}
  rerun_seeds: [0, 1, 2]
# The CEM-style finite-budget audit: per anchor, `draws` random subsets of B candidates; each
# scorer picks its top choice from the subset (cached scores, regret against the pool's best).
budget:
  envs: [pointmaze, wall]
  sizes: [2, 4, 8, 12]
  draws: 200
  scorers: [official_l2, probe, hard_baseline, context_alignment]
# The encoder-swap visual examples (results/figures/vjepa_mirage_examples.*): the backbone whose
# scores pick the shown candidate (per model source; official: a name under official.swap), and
# how many evenly spaced states of each rollout are drawn.
examples:
  backbone: {local: vjepa, official: vjepa2_vitg16}
  frames: 6
  size: 96
# Your own world models (README "Audit your own world model"): each is scored on every pool of
# `scoring:` by the score rule (traced, leakage-audited, fingerprinted by its source files) and
# audited in results/tables/plugin_audits.csv; examples/ holds two worked ones.
plugins: {}
# Official mode (models: official): the released checkpoints and their dims. data_stats are the
# released normalisation statistics per env dimension (per ONE env action; a model action tiles
# them frameskip times), as the official code hard-codes them: facebookresearch/jepa-wms
# @6eafb1486175935e4be1ded8b26fdc747ff57b7a, app/plan_common/datasets/__init__.py, DATA_STATS
# (tests/data/official-data-stats.json is that table; a test checks these values equal it). An
# env whose statistics are null is refused by official scoring. Frames, units and renderers of
# each env against the release: docs/official-mode.md.
official:
  encoder: {checkpoint: dinov2_vits14, img_size: 518, patch_size: 14, embed_dim: 384, depth: 12, num_heads: 6, mlp_ratio: 4.0}
  image_size: 224
  predictor: {pred_dim: 384, proprio_emb_dim: 16, depth: 6, num_heads: 16, mlp_ratio: 4.0}
  envs:
    pusht:
      checkpoint: jepa_wm_pusht
      data_stats:
        action_mean: [-0.008700000122189522, 0.006800000090152025]
        action_std: [0.20190000534057617, 0.20020000636577606]
        proprio_mean: [236.61549377441406, 264.5674133300781, -2.9303202629089355, 2.543079137802124]
        proprio_std: [101.12020111083984, 87.01119995117188, 74.8455581665039, 74.14009094238281]
    metaworld:
      checkpoint: jepa_wm_metaworld
      data_stats:
        action_mean: [0.005723577458411455, 0.15735651552677155, -0.1396457850933075, 0.1998193860054016]
        action_std: [0.7359239459037781, 0.73408043384552, 0.7182977199554443, 0.743205726146698]
        proprio_mean: [-0.0029392109718173742, 0.6544238924980164, 0.15410053730010986, 0.6402314901351929]
        proprio_std: [0.10431358963251114, 0.11230525374412537, 0.07981759309768677, 0.26138949394226074]
    pointmaze:
      checkpoint: jepa_wm_pointmaze
      data_stats:
        action_mean: [7.821338658686727e-05, 0.0006003659800626338]
        action_std: [0.5769129991531372, 0.577587902545929]
        proprio_mean: [1.8130563497543335, 1.9377127885818481, -0.0039275349117815495, -0.019777977839112282]
        proprio_std: [1.0055010318756104, 0.9630089402198792, 1.6802769899368286, 1.9319307804107666]
    wall:
      checkpoint: jepa_wm_wall
      data_stats:
        action_mean: [-0.005564616061747074, 0.013197818771004677]
        action_std: [0.752332866191864, 0.7466897964477539]
        proprio_mean: [31.89451026916504, 31.81402015686035]
        proprio_std: [17.663522720336914, 17.27516746520996]
  # The encoder swap in official mode (Table 3, Figure 2, Table 7): each released frozen encoder,
  # named by its `checkpoints:` entry, under a DINO-WM predictor at the encoder's width trained in
  # this DAG (the paper's swap models are not released) on the offline datasets re-rendered at
  # image_size, with the local predictors' recipe and budget: only the backbone changes. DINOv2
  # ViT-S/14 is the matched-budget control. Dims as the released files (arcbench.models.vjepa).
  # GPU-sized: see README "Official mode" for the measured CPU cost.
  swap:
    image_size: 224 # the rendered frames; V-JEPA resizes them to its input_size (256) first
    encode_batch: 16 # frames per encoder call
    predictor: {depth: 6, num_heads: 16, dim_head: 64, mlp_dim: 2048, num_frames: 4, proprio_emb_dim: 20, action_emb_dim: 10}
    backbones:
      dinov2_vits14: {family: dinov2, img_size: 518, patch_size: 14, embed_dim: 384, depth: 12, num_heads: 6, mlp_ratio: 4.0}
      vjepa1_vitl16: {family: vjepa, version: 1, embed_dim: 1024, depth: 24, num_heads: 16, mlp_hidden: 4096, img_size: 224, num_frames: 16, normalize_reps: false, input_size: 256}
      vjepa2_vitl16: {family: vjepa, version: 2, embed_dim: 1024, depth: 24, num_heads: 16, mlp_hidden: 4096, img_size: 256, num_frames: 16, normalize_reps: false, input_size: 256}
      vjepa2_vitg16: {family: vjepa, version: 2, embed_dim: 1408, depth: 40, num_heads: 22, mlp_hidden: 6144, img_size: 256, num_frames: 16, normalize_reps: true, input_size: 256}
# Committed locks of the test split's anchors and candidates, per scale and env.
locks: locks
# Environment settings shared by every scale.
envs:
  horizon: 30 # env steps per candidate: 6 chunks x frameskip 5
  grid_horizon: 30 # moves per grid candidate
  grid_k: 4 # each maze cell split into k x k sub-cells
  image_size: 64 # observation size of datasets and local models (the official models use 224)
  # An anchor is useful when max - min true cost over its candidates exceeds tau.
  useful_tau:
    pointmaze: 0.05
    wall: 0.01
    pusht: 0.01
    metaworld: 0.005
    umaze: 1
    fourrooms: 1
    umaze_straddle: 1
    fourrooms_straddle: 1
  families:
    pointmaze: {expert: 2, straight_to_goal: 3, random_iid: 4, random_constant: 2, zero_action: 1}
    wall: {expert: 2, straight_to_goal: 3, random_iid: 4, random_constant: 2, zero_action: 1}
    pusht: {expert_replay: 4, noisy_heuristic: 8, random_iid: 8, random_constant: 6, workspace_cycle: 4, zero_action: 2}
    metaworld: {expert: 4, noisy_heuristic: 8, random_iid: 8, sinusoidal_xyz: 6, random_constant: 4, zero_action: 2}
    umaze: {bfs_prefix: 2, straight_line: 3, random_walk: 5, stay: 1, random_constant: 1}
    fourrooms: {bfs_prefix: 2, straight_line: 3, random_walk: 5, stay: 1, random_constant: 1}
    umaze_straddle: {bfs_prefix: 2, straight_line: 3, random_walk: 5, stay: 1, random_constant: 1}
    fourrooms_straddle: {bfs_prefix: 2, straight_line: 3, random_walk: 5, stay: 1, random_constant: 1}
# The topology stress's wall-straddling protocol (envs umaze_straddle, fourrooms_straddle; the
# uniform protocol is umaze, fourrooms): start and goal whose straight segment crosses a wall,
# breadth-first distance >= detour_factor x Euclidean and > horizon (no candidate reaches the
# goal), and every shortest path `horizon` moves on no closer to the goal than the start (going
# around is Euclidean-worse): the choice is between going around and pushing toward the wall.
topology: {detour_factor: 1.5, horizon: 8}
# The closed loop (Table 6, Figure 5): the CEM planner on the frozen world model in the real
# simulators, every replan interval k on paired episodes. Episodes are 30 env steps (6 chunks),
# as the official PointMaze, Push-T and Wall configs; success is the official criterion.
closed_loop:
  envs: [pointmaze, pusht, wall, metaworld]
  # The planning objectives: the first is the primary one (Table 6, the gap study, the cadence
  # audit and the paper comparison use it); every other one runs the closed loop of the
  # `objective_families` again, so the tables show which channel plans (visual_l2: the latent
  # alone, without the proprio term).
  objective: [official_l2, visual_l2]
  objective_families: [lewm]
  steps: {pointmaze: 30, pusht: 30, wall: 30, metaworld: 100} # env steps, the official episode lengths
  diagnosis_envs: [pointmaze, pusht] # the planning diagnosis (why k=1 sits near the floor): the paper's domains
  # The local model families the closed-loop studies and the diagnosis run under `models: local`:
  # `local` (the JEPA-WM-layout stand-in), `lewm` (the end-to-end JEPA) and `proprio_only` (a
  # control: lewm's recipe, dataset and budget without the image input, planned with
  # proprio_l2). Under `models: official` the released models run instead.
  local_families: [local, lewm, proprio_only]
  # Floor baselines on the masking study's episodes (no model, no k): the zero action, and random
  # actions (uniform in the env's action box, else the CEM's initial sampling distribution).
  floors: [zero_action, random_action]
# The encoder-swap cadence audit (Table 7, Figure 6): the closed loop with each local backbone
# of the encoder swap (Push-T, MetaWorld), predictor, objective and CEM budget held fixed; the
# k1/k6 ratio is "degenerate" where k=6 success is 0 or k=1 success is below `floor`.
cadence: {ks: [1, 6], floor: 0.10}
# The fixed-candidate-to-closed-loop gap (section 5.2): the action-only localizability probe
# (one per plan length, fitted on the train pool's prefixes executed in the simulator) in the
# CEM loop of the masking study's env and budget at k; each planner is the probe cost's weight
# (0 = raw CEM; mixtures standardise both costs per candidate set; 1 = pure probe-guided CEM).
gap:
  envs: [pointmaze]
  k: 1
  planners: {raw: 0.0, mix25: 0.25, mix50: 0.5, probe: 1.0}
  probe: {family: extra_trees, n_estimators: 100, min_samples_leaf: 1} # the paper's PointMaze probe family
# Counts per scale (never in code). Pools: per env and split, the pool seeds (disjoint across
# splits) and anchors per seed. FourRooms pool seeds also pick the door layout.
scales:
  smoke:
    closed_loop: {seeds: [100, 101], episodes: {pointmaze: 1, pusht: 1, wall: 1, metaworld: 1}, sweep_ks: [1, 6], confirm_ks: [1, 6], planner: {iterations: 2, samples: 8, elites: 2, horizon: 6}, diagnosis: {episodes: 1, planner: {iterations: 3, samples: 12, elites: 3, horizon: 6}}}
    cadence: {seeds: [200, 201], episodes: {pusht: 1, metaworld: 1}, planner: {iterations: 2, samples: 8, elites: 2, horizon: 6}}
    gap: {episodes: {raw: 1, mix25: 1, mix50: 1, probe: 1}} # per closed-loop seed
    training: {encoder_steps: 5, predictor_epochs: 1, undertraining_epochs: [2], heldout_trajectories: 4} # plumbing, not learning: each step ~0.85 s
    pools:
      pointmaze: {train: {seeds: [1], anchors: 6}, val: {seeds: [2], anchors: 6}, test: {seeds: [0], anchors: 6}}
      wall: {train: {seeds: [1], anchors: 6}, val: {seeds: [2], anchors: 6}, test: {seeds: [0], anchors: 6}}
      pusht: {test: {seeds: [0], anchors: 3}}
      metaworld: {test: {seeds: [0], anchors: 3}}
      umaze: {test: {seeds: [0], anchors: 8}}
      fourrooms: {test: {seeds: [0, 1], anchors: 4}}
      umaze_straddle: {test: {seeds: [0], anchors: 8}}
      fourrooms_straddle: {test: {seeds: [0, 1], anchors: 4}}
    lewm: # the end-to-end JEPA's dataset and optimiser steps per env, and its development episodes
      dev_episodes: {pointmaze: 1, wall: 1, pusht: 1, metaworld: 1}
      steps: {pointmaze: 4, wall: 4, pusht: 4, metaworld: 4}
      datasets:
        pointmaze: {trajectories: 8, length: 30}
        wall: {trajectories: 8, length: 30}
        pusht: {trajectories: 8, length: 30}
        metaworld: {trajectories: 8, length: 30}
    datasets: # trajectories x env steps per env (images every frameskip-th step)
      pointmaze: {trajectories: 8, length: 30}
      wall: {trajectories: 8, length: 30}
      pusht: {trajectories: 8, length: 30}
      metaworld: {trajectories: 8, length: 30}
  default:
    closed_loop: {seeds: [100, 101, 102], episodes: {pointmaze: 6, pusht: 6, wall: 6, metaworld: 2}, sweep_ks: [1, 2, 4, 6], confirm_ks: [1, 6], planner: {iterations: 5, samples: 64, elites: 8, horizon: 6}, diagnosis: {episodes: 3, planner: {iterations: 30, samples: 300, elites: 10, horizon: 6}}}
    cadence: {seeds: [200, 201, 202, 203, 204], episodes: {pusht: 2, metaworld: 1}, planner: {iterations: 10, samples: 128, elites: 16, horizon: 6}}
    gap: {episodes: {raw: 4, mix25: 4, mix50: 4, probe: 4}}
    # Checked by the undertraining table (docs/methods/undertraining.md): Push-T's predictor is
    # best at 6 epochs (10 and 20 are no better); MetaWorld's 12 epochs at its learning rate
    # (local_models.predictor_lr, chosen on development data) beat 6, and 20 and 40 are no
    # better. The sweep goes past each env's budget. PointMaze and Wall are not swept.
    training:
      encoder_steps: 400
      predictor_epochs: {pointmaze: 6, wall: 6, pusht: 6, metaworld: 12}
      undertraining_epochs: {pusht: [1, 2, 10, 20], metaworld: [1, 2, 6, 20, 40]}
      heldout_trajectories: 60 # development trajectories of each budget's held-out loss
    pools:
      pointmaze: {train: {seeds: [1], anchors: 512}, val: {seeds: [2], anchors: 128}, test: {seeds: [0], anchors: 128}}
      wall: {train: {seeds: [1], anchors: 512}, val: {seeds: [2], anchors: 128}, test: {seeds: [0], anchors: 128}}
      pusht: {test: {seeds: [0, 1], anchors: 100}}
      metaworld: {test: {seeds: [0, 1], anchors: 100}}
      umaze: {test: {seeds: [0], anchors: 128}}
      fourrooms: {test: {seeds: [0, 1], anchors: 64}}
      umaze_straddle: {test: {seeds: [0], anchors: 128}}
      fourrooms_straddle: {test: {seeds: [0, 1], anchors: 64}}
    # the end-to-end JEPA: each env's training within 10 CPU-minutes, its dataset included;
    # development episodes as many as MetaWorld's 100-step oracle episodes allow
    lewm:
      dev_episodes: {pointmaze: 24, wall: 24, pusht: 24, metaworld: 2}
      steps: {pointmaze: 600, wall: 600, pusht: 600, metaworld: 600}
      datasets:
        pointmaze: {trajectories: 2000, length: 50}
        wall: {trajectories: 2000, length: 50}
        pusht: {trajectories: 1000, length: 50}
        metaworld: {trajectories: 300, length: 50}
    datasets:
      pointmaze: {trajectories: 400, length: 50}
      wall: {trajectories: 400, length: 50}
      pusht: {trajectories: 400, length: 50}
      metaworld: {trajectories: 300, length: 50}
  paper:
    closed_loop: {seeds: [100, 101, 102], episodes: {pointmaze: 48, pusht: 48, wall: 48, metaworld: 48}, sweep_ks: [1, 2, 4, 6], confirm_ks: [1, 6], planner: {iterations: 5, samples: 64, elites: 8, horizon: 6}, diagnosis: {episodes: 12, planner: {iterations: 30, samples: 300, elites: 10, horizon: 6}}}
    cadence: {seeds: [200, 201, 202, 203, 204], episodes: {pusht: 24, metaworld: 12}, planner: {iterations: 10, samples: 128, elites: 16, horizon: 6}}
    gap: {episodes: {raw: 16, mix25: 16, mix50: 16, probe: 4}} # 48 and 12 over the 3 seeds, as the paper
    # The paper's counts are its anchors, candidates, seeds and episodes; the local stand-ins'
    # budget (encoder steps, predictor epochs, datasets) is ours, the default's, where its
    # undertraining table shows the numbers stopped moving (a larger budget no better).
    training:
      encoder_steps: 400
      predictor_epochs: {pointmaze: 6, wall: 6, pusht: 6, metaworld: 12}
      undertraining_epochs: {pusht: [1, 2, 10, 20], metaworld: [1, 2, 6, 20, 40]}
      heldout_trajectories: 60 # development trajectories of each budget's held-out loss
    pools:
      pointmaze: {train: {seeds: [1], anchors: 1024}, val: {seeds: [2], anchors: 256}, test: {seeds: [0], anchors: 256}}
      wall: {train: {seeds: [1], anchors: 1024}, val: {seeds: [2], anchors: 256}, test: {seeds: [0], anchors: 256}}
      pusht: {test: {seeds: [0, 1, 2, 3, 4], anchors: 150}}
      metaworld: {test: {seeds: [0, 1, 2, 3, 4], anchors: 150}}
      umaze: {test: {seeds: [0], anchors: 256}}
      fourrooms: {test: {seeds: [0, 1, 2, 3, 4], anchors: 128}}
      umaze_straddle: {test: {seeds: [0], anchors: 256}}
      fourrooms_straddle: {test: {seeds: [0, 1, 2, 3, 4], anchors: 128}}
    # the end-to-end JEPA: each env's training within 10 CPU-minutes, its dataset included;
    # development episodes as many as MetaWorld's 100-step oracle episodes allow
    lewm:
      dev_episodes: {pointmaze: 24, wall: 24, pusht: 24, metaworld: 2}
      steps: {pointmaze: 600, wall: 600, pusht: 600, metaworld: 600}
      datasets:
        pointmaze: {trajectories: 2000, length: 50}
        wall: {trajectories: 2000, length: 50}
        pusht: {trajectories: 1000, length: 50}
        metaworld: {trajectories: 300, length: 50}
    datasets: # the default's (see training above)
      pointmaze: {trajectories: 400, length: 50}
      wall: {trajectories: 400, length: 50}
      pusht: {trajectories: 400, length: 50}
      metaworld: {trajectories: 300, length: 50}
