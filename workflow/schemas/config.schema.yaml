$schema: "https://json-schema.org/draft/2020-12/schema"
description: ARC-Bench workflow configuration
type: object
additionalProperties: false
required: [scale, models, device, seed, store, threads, allow_unpinned, fetch, checkpoints, locks, envs, scales, local_models, lewm, scoring, official, audits, cost_sensitivity, probe, budget, examples, closed_loop, cadence, gap, topology]
properties:
  scale:
    description: which counts to use
    enum: [smoke, default, paper]
  models:
    description: local (trained in the DAG) or official (released checkpoints)
    enum: [local, official]
  device:
    description: torch device for encoders, predictors, training and scoring
    enum: [cpu, cuda]
  seed:
    description: root seed; every stream is derived from it
    type: integer
    minimum: 0
  store:
    description: root of the content-addressed artifact store
    type: string
    minLength: 1
  threads:
    description: threads per heavy rule
    type: object
    additionalProperties: false
    required: [fetch, datasets, candidates, costs, train, score]
    properties:
      train: {type: integer, minimum: 1}
      score: {type: integer, minimum: 1}
      fetch: {type: integer, minimum: 1}
      datasets: {type: integer, minimum: 1}
      candidates: {type: integer, minimum: 1}
      costs: {type: integer, minimum: 1}
  allow_unpinned:
    description: allow downloading a checkpoint whose sha256 is null
    type: boolean
  fetch:
    type: object
    additionalProperties: false
    required: [retries, backoff_s, timeout_s]
    properties:
      retries: {type: integer, minimum: 0, maximum: 20}
      backoff_s: {type: number, minimum: 0}
      timeout_s: {type: number, exclusiveMinimum: 0}
  checkpoints:
    description: checkpoints the fetch rule can download, by name
    type: object
    propertyNames: {pattern: "^[A-Za-z0-9_.-]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [url, sha256]
      properties:
        url: {type: string, pattern: "^(https?|file)://.+"}
        sha256: {type: [string, "null"], pattern: "^[0-9a-f]{64}$"}
        size: {type: integer, minimum: 0}
  locks:
    description: folder of the committed test-split locks (locks/<scale>/<env>.json)
    type: string
    minLength: 1
  envs:
    type: object
    additionalProperties: false
    required: [horizon, grid_horizon, grid_k, image_size, useful_tau, families]
    properties:
      image_size: {type: integer, minimum: 16, maximum: 512}
      horizon: {type: integer, minimum: 1}
      grid_horizon: {type: integer, minimum: 1}
      grid_k: {type: integer, minimum: 1, maximum: 16}
      useful_tau:
        type: object
        additionalProperties: false
        propertyNames: {$ref: "#/$defs/env"}
        patternProperties: {".*": {type: number, minimum: 0}}
      families:
        type: object
        additionalProperties: false
        propertyNames: {$ref: "#/$defs/env"}
        patternProperties:
          ".*":
            type: object
            minProperties: 1
            additionalProperties: {type: integer, minimum: 1}
  scales:
    type: object
    additionalProperties: false
    required: [smoke, default, paper]
    patternProperties:
      ".*":
        type: object
        additionalProperties: false
        required: [pools, datasets, training, closed_loop, cadence, gap, lewm]
        properties:
          lewm:
            description: the end-to-end JEPA (model lewm) - optimiser steps and its own dataset per env
            type: object
            additionalProperties: false
            required: [steps, datasets, dev_episodes]
            properties:
              dev_episodes: {description: development episodes per env (k=1 at the masking budget, model and oracle), type: object, additionalProperties: {type: integer, minimum: 1}}
              steps: {type: object, additionalProperties: {type: integer, minimum: 1}}
              datasets:
                type: object
                additionalProperties:
                  type: object
                  additionalProperties: false
                  required: [trajectories, length]
                  properties:
                    trajectories: {type: integer, minimum: 2}
                    length: {type: integer, minimum: 5}
          gap:
            description: the closed-loop gap - episodes per closed-loop seed for each planner (raw must run at least every other planner's)
            type: object
            additionalProperties: false
            required: [episodes]
            properties:
              episodes: {type: object, additionalProperties: {type: integer, minimum: 1}, minProperties: 1}
          cadence:
            description: the encoder-swap cadence audit - episode seeds (disjoint from the pools'), episodes per seed per env, the CEM budget
            type: object
            additionalProperties: false
            required: [seeds, episodes, planner]
            properties:
              seeds: {type: array, items: {type: integer, minimum: 0}, minItems: 1, maxItems: 10, uniqueItems: true}
              episodes: {type: object, additionalProperties: {type: integer, minimum: 1}}
              planner: {$ref: "#/$defs/planner"}
          closed_loop:
            description: episode seeds (disjoint from the pools'), episodes per seed, the first seed's sweep of k and the other seeds' k, the CEM budget
            type: object
            additionalProperties: false
            required: [seeds, episodes, sweep_ks, confirm_ks, planner, diagnosis]
            properties:
              diagnosis:
                description: the planning diagnosis - episodes of the first seed re-planned, and the official CEM budget
                type: object
                additionalProperties: false
                required: [episodes, planner]
                properties:
                  episodes: {type: integer, minimum: 1}
                  planner: {$ref: "#/$defs/planner"}
              seeds: {type: array, items: {type: integer, minimum: 0}, minItems: 1, uniqueItems: true}
              episodes: {description: episodes per seed, per closed-loop env, type: object, additionalProperties: {type: integer, minimum: 1}}
              sweep_ks: {type: array, items: {type: integer, minimum: 1}, minItems: 1, uniqueItems: true}
              confirm_ks: {type: array, items: {type: integer, minimum: 1}, minItems: 2, uniqueItems: true}
              planner: {$ref: "#/$defs/planner"}
          training:
            type: object
            additionalProperties: false
            required: [encoder_steps, predictor_epochs, undertraining_epochs]
            properties:
              undertraining_epochs:
                description: predictor epochs of the undertraining control (besides predictor_epochs), one list for every env or one per sweep env
                type: [array, object]
                uniqueItems: true
                items: {type: integer, minimum: 1}
                additionalProperties: false
                required: [pusht, metaworld]
                properties:
                  pusht: {$ref: "#/$defs/epoch_list"}
                  metaworld: {$ref: "#/$defs/epoch_list"}
              encoder_steps: {type: integer, minimum: 1}
              predictor_epochs:
                description: predictor epochs of the audited local models, one count for every env or one per env (set by the undertraining table)
                type: [integer, object]
                minimum: 1
                additionalProperties: false
                required: [pointmaze, wall, pusht, metaworld]
                properties:
                  pointmaze: {type: integer, minimum: 1}
                  wall: {type: integer, minimum: 1}
                  pusht: {type: integer, minimum: 1}
                  metaworld: {type: integer, minimum: 1}
          datasets:
            type: object
            additionalProperties: false
            propertyNames: {enum: [pointmaze, wall, pusht, metaworld]}
            patternProperties:
              ".*":
                type: object
                additionalProperties: false
                required: [trajectories, length]
                properties:
                  trajectories: {type: integer, minimum: 1}
                  length: {type: integer, minimum: 5, multipleOf: 5}
          pools:
            type: object
            additionalProperties: false
            propertyNames: {$ref: "#/$defs/env"}
            patternProperties:
              ".*":
                type: object
                additionalProperties: false
                propertyNames: {enum: [train, val, test]}
                patternProperties:
                  ".*":
                    type: object
                    additionalProperties: false
                    required: [seeds, anchors]
                    properties:
                      seeds: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0}}
                      anchors: {type: integer, minimum: 1}
  lewm:
    description: the end-to-end JEPA in LeWorldModel's recipe (arcbench.models.lewm) - its dims, optimiser, unroll length, SIGReg and the development episodes used to choose them
    type: object
    additionalProperties: false
    required: [arch, batch, lr, rollout_steps, sigreg, val_fraction, dev_seed]
    properties:
      arch:
        type: object
        additionalProperties: false
        required: [channels, hidden, latent, pred_hidden, pred_depth]
        properties:
          channels: {type: array, items: {type: integer, minimum: 1}, minItems: 1}
          hidden: {type: integer, minimum: 1}
          latent: {type: integer, minimum: 1}
          pred_hidden: {type: integer, minimum: 1}
          pred_depth: {type: integer, minimum: 1}
      batch: {type: integer, minimum: 2}
      lr: {type: number, exclusiveMinimum: 0}
      rollout_steps: {type: integer, minimum: 1}
      sigreg:
        type: object
        additionalProperties: false
        required: [weight, projections, knots]
        properties:
          weight: {type: number, minimum: 0}
          projections: {type: integer, minimum: 1}
          knots: {type: integer, minimum: 3}
      val_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      dev_seed: {description: the development episodes' seed, for model selection (disjoint from every pool and closed-loop seed), type: integer, minimum: 0}
  local_models:
    type: object
    additionalProperties: false
    required: [variant, encoder, predictor, encoder_lr, encoder_batch, predictor_lr, predictor_batch, hist, rollout_steps]
    properties:
      variant: {enum: [dinov2, vjepa, random]}
      encoder:
        type: object
        additionalProperties: false
        required: [patch_size, embed_dim, depth, num_heads, mlp_ratio]
        properties:
          patch_size: {type: integer, minimum: 1}
          embed_dim: {type: integer, minimum: 8, maximum: 128}
          depth: {type: integer, minimum: 1, maximum: 4}
          num_heads: {type: integer, minimum: 1}
          mlp_ratio: {type: number, exclusiveMinimum: 0}
      predictor: {$ref: "#/$defs/predictor"}
      encoder_lr: {type: number, exclusiveMinimum: 0}
      encoder_batch: {type: integer, minimum: 1}
      predictor_lr: {type: number, exclusiveMinimum: 0}
      predictor_batch: {type: integer, minimum: 1}
      hist: {type: integer, minimum: 1}
      rollout_steps: {type: integer, minimum: 1}
  scoring:
    type: object
    additionalProperties: false
    required: [envs, splits, scorers, batch, alpha, ctxt_window]
    properties:
      envs: {type: array, items: {enum: [pusht, metaworld, pointmaze, wall]}, uniqueItems: true}
      splits: {type: array, items: {enum: [train, val, test]}, uniqueItems: true}
      scorers: {type: array, items: {enum: [official_l2, l1, repr_sim]}, uniqueItems: true, minItems: 1}
      batch: {type: integer, minimum: 1}
      alpha: {type: number, minimum: 0}
      ctxt_window: {type: integer, minimum: 1}
  cost_sensitivity:
    description: the official evaluation's true cost beside ours (cost_definition_sensitivity table)
    type: object
    additionalProperties: false
    required: [useful_tau]
    properties:
      useful_tau:
        type: object
        additionalProperties: false
        required: [pointmaze, wall, pusht, metaworld]
        patternProperties:
          ".*": {type: number, minimum: 0}
  audits:
    type: object
    additionalProperties: false
    required: [level, resamples]
    properties:
      level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      resamples: {type: integer, minimum: 100}
  probe:
    type: object
    additionalProperties: false
    required: [envs, grid, hard, rerun_seeds]
    properties:
      envs: {type: array, items: {enum: [pointmaze, wall]}, minItems: 1}
      grid:
        type: object
        description: "probe families -> {hyperparameter: [values]}, all selected on val"
        additionalProperties: false
        minProperties: 1
        properties:
          extra_trees:
            type: object
            additionalProperties: false
            required: [n_estimators, min_samples_leaf]
            properties:
              n_estimators: {type: array, items: {type: integer, minimum: 1}, minItems: 1}
              min_samples_leaf: {type: array, items: {type: integer, minimum: 1}, minItems: 1}
          knn:
            type: object
            additionalProperties: false
            required: [k]
            properties:
              k: {type: array, items: {type: integer, minimum: 1}, minItems: 1}
      hard:
        type: object
        description: "per env, the hard-baseline family and its grid (selected on val)"
        additionalProperties:
          type: object
          minProperties: 1
          maxProperties: 1
          properties:
            linear_dynamics: {type: object, additionalProperties: false}
            latent_ridge:
              type: object
              additionalProperties: false
              required: [alpha]
              properties:
                alpha: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1}
          additionalProperties: false
      rerun_seeds: {type: array, items: {type: integer, minimum: 0}, minItems: 1}
  budget:
    type: object
    additionalProperties: false
    required: [envs, sizes, draws, scorers]
    properties:
      envs: {type: array, items: {enum: [pointmaze, wall]}, minItems: 1}
      sizes: {type: array, items: {type: integer, minimum: 1}, minItems: 1}
      draws: {type: integer, minimum: 1}
      scorers: {type: array, items: {type: string}, minItems: 1}
  cadence:
    description: the encoder-swap cadence audit (Table 7, Figure 6); counts per scale in scales.<scale>.cadence
    type: object
    additionalProperties: false
    required: [ks, floor]
    properties:
      ks: {type: array, items: {type: integer, minimum: 1}, minItems: 2, maxItems: 2, uniqueItems: true}
      floor: {type: number, minimum: 0, maximum: 1}
  topology:
    description: the wall-straddling topology-stress protocol (envs umaze_straddle, fourrooms_straddle)
    type: object
    additionalProperties: false
    required: [detour_factor, horizon]
    properties:
      detour_factor: {description: breadth-first / Euclidean distance of start and goal at least this, type: number, minimum: 1}
      horizon: {description: moves per candidate (every anchor's geodesic exceeds it), type: integer, minimum: 1}
  gap:
    description: the fixed-candidate-to-closed-loop gap (section 5.2); counts per scale in scales.<scale>.gap
    type: object
    additionalProperties: false
    required: [envs, k, planners, probe]
    properties:
      envs: {description: closed-loop envs with a planar position (state dims 0-1), type: array, items: {enum: [pointmaze, wall]}, minItems: 1, uniqueItems: true}
      k: {type: integer, minimum: 1}
      planners: {description: planner name -> the probe cost's weight (raw must be 0), type: object, required: [raw], properties: {raw: {const: 0}}, additionalProperties: {type: number, minimum: 0, maximum: 1}}
      probe: {description: the action-only probe's family and hyperparameters (arcbench.probe.models), type: object, required: [family]}
  closed_loop:
    description: the closed-loop masking study (Table 6, Figure 5); counts per scale in scales.<scale>.closed_loop
    type: object
    additionalProperties: false
    required: [envs, objective, steps, diagnosis_envs, local_families]
    properties:
      local_families: {description: "the local model families the closed-loop studies and the diagnosis run under models: local (local: the JEPA-WM-layout stand-in; lewm: the end-to-end JEPA)", type: array, items: {enum: [local, lewm]}, minItems: 1, uniqueItems: true}
      envs: {type: array, items: {enum: [pointmaze, wall, pusht, metaworld]}, minItems: 1, uniqueItems: true}
      objective: {enum: [official_l2, l1, repr_sim]}
      diagnosis_envs: {type: array, items: {enum: [pointmaze, wall, pusht, metaworld]}, uniqueItems: true}
      steps: {description: env steps of an episode, per env, type: object, additionalProperties: {type: integer, minimum: 5, multipleOf: 5}}
  examples:
    type: object
    additionalProperties: false
    required: [backbone, frames, size]
    properties:
      backbone:
        description: the encoder-swap backbone whose picks the examples show, per model source
        type: object
        additionalProperties: false
        required: [local, official]
        properties:
          local: {enum: [dinov2, vjepa, random]}
          official: {type: string, description: a backbone under official.swap.backbones}
      frames: {type: integer, minimum: 2}
      size: {type: integer, minimum: 16}
  plugins:
    description: users' world models, scored and audited by the same rules (arcbench.models.plugins)
    type: object
    propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [factory]
      properties:
        kind: {enum: [latent, scorer], default: latent, description: "latent (default): a LatentWorldModel; scorer: a CandidateScorer"}
        factory: {type: string, pattern: "^[A-Za-z_][A-Za-z0-9_.]*:[A-Za-z_][A-Za-z0-9_]*$"}
        path: {type: string, description: folder prepended to sys.path (relative to the checkout)}
        args: {type: object, description: keyword arguments of the factory}
        closed_loop: {type: boolean, description: "a latent plug-in the CEM planner drives: closed-loop masking rows"}
        inputs:
          description: files the DAG provides, passed to the factory by key ({env} is filled in)
          type: object
          additionalProperties: {type: string}
  official:
    type: object
    additionalProperties: false
    required: [encoder, image_size, predictor, envs, swap]
    properties:
      encoder:
        type: object
        additionalProperties: false
        required: [checkpoint, img_size, patch_size, embed_dim, depth, num_heads, mlp_ratio]
        properties:
          checkpoint: {type: string}
          img_size: {type: integer, minimum: 1}
          patch_size: {type: integer, minimum: 1}
          embed_dim: {type: integer, minimum: 1}
          depth: {type: integer, minimum: 1}
          num_heads: {type: integer, minimum: 1}
          mlp_ratio: {type: number, exclusiveMinimum: 0}
      image_size: {type: integer, minimum: 1}
      predictor: {$ref: "#/$defs/predictor"}
      envs:
        type: object
        additionalProperties: false
        propertyNames: {enum: [pusht, metaworld, pointmaze, wall]}
        patternProperties:
          ".*":
            type: object
            additionalProperties: false
            required: [checkpoint, data_stats]
            properties:
              checkpoint: {type: string}
              data_stats:
                type: object
                additionalProperties: false
                required: [action_mean, action_std, proprio_mean, proprio_std]
                patternProperties:
                  ".*": {type: [array, "null"], items: {type: number}}
      swap:
        description: the official encoder swap - released frozen encoders under DINO-WM predictors trained in the DAG
        type: object
        additionalProperties: false
        required: [image_size, encode_batch, predictor, backbones]
        properties:
          image_size: {type: integer, minimum: 1}
          encode_batch: {type: integer, minimum: 1}
          predictor:
            type: object
            additionalProperties: false
            required: [depth, num_heads, dim_head, mlp_dim, num_frames, proprio_emb_dim, action_emb_dim]
            properties:
              depth: {type: integer, minimum: 1}
              num_heads: {type: integer, minimum: 1}
              dim_head: {type: integer, minimum: 1}
              mlp_dim: {type: integer, minimum: 1}
              num_frames: {type: integer, minimum: 2}
              proprio_emb_dim: {type: integer, minimum: 1}
              action_emb_dim: {type: integer, minimum: 1}
          backbones:
            description: released encoders by their checkpoints entry, with their dims
            type: object
            minProperties: 1
            additionalProperties:
              oneOf:
                - type: object
                  additionalProperties: false
                  required: [family, img_size, patch_size, embed_dim, depth, num_heads, mlp_ratio]
                  properties:
                    family: {const: dinov2}
                    img_size: {type: integer, minimum: 1}
                    patch_size: {type: integer, minimum: 1}
                    embed_dim: {type: integer, minimum: 1}
                    depth: {type: integer, minimum: 1}
                    num_heads: {type: integer, minimum: 1}
                    mlp_ratio: {type: number, exclusiveMinimum: 0}
                - type: object
                  additionalProperties: false
                  required: [family, version, embed_dim, depth, num_heads, mlp_hidden, img_size, num_frames, normalize_reps, input_size]
                  properties:
                    family: {const: vjepa}
                    version: {enum: [1, 2]}
                    embed_dim: {type: integer, minimum: 1}
                    depth: {type: integer, minimum: 1}
                    num_heads: {type: integer, minimum: 1}
                    mlp_hidden: {type: integer, minimum: 1}
                    img_size: {type: integer, minimum: 16}
                    num_frames: {type: integer, minimum: 2}
                    normalize_reps: {type: boolean}
                    input_size: {type: integer, minimum: 16}
$defs:
  epoch_list: {type: array, uniqueItems: true, items: {type: integer, minimum: 1}}
  planner:
    type: object
    additionalProperties: false
    required: [iterations, samples, elites, horizon]
    properties:
      iterations: {type: integer, minimum: 1}
      samples: {type: integer, minimum: 2}
      elites: {type: integer, minimum: 2}
      horizon: {type: integer, minimum: 1}
      var_scale: {type: number, exclusiveMinimum: 0}
  predictor:
    type: object
    additionalProperties: false
    required: [pred_dim, proprio_emb_dim, depth, num_heads, mlp_ratio]
    properties:
      pred_dim: {type: integer, minimum: 1}
      proprio_emb_dim: {type: integer, minimum: 1}
      depth: {type: integer, minimum: 1}
      num_heads: {type: integer, minimum: 1}
      mlp_ratio: {type: number, exclusiveMinimum: 0}
  env:
    enum: [pointmaze, wall, pusht, metaworld, umaze, fourrooms, umaze_straddle, fourrooms_straddle]
