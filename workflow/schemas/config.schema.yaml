# The schema of config.yaml: every key, its type and constraints, and a description that
# docs/configuration.md is generated from (python -m arcbench.report.config_reference).
$schema: https://json-schema.org/draft/2020-12/schema
description: ARC-Bench workflow configuration
type: object
additionalProperties: false
required: [scale, models, device, seed, store, job_server, threads, allow_unpinned, fetch, checkpoints, locks, envs,
  scales, local_models, lewm, scoring, official, audits, cost_sensitivity, probe, budget, examples, closed_loop,
  cadence, gap, topology]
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
  job_server:
    description: >-
      run a local run's untraced jobs by fork of one warm interpreter (arcbench.infra.jobserver);
      it changes how jobs start, never what they write
    type: boolean
  threads:
    description: threads per heavy rule
    type: object
    additionalProperties: false
    required: [fetch, datasets, candidates, costs, train, score]
    properties:
      train:
        description: threads of a training job (encoders, predictors, the end-to-end JEPA)
        type: integer
        minimum: 1
      score:
        description: threads of a score job (and of the closed-loop and probe jobs that unroll a model)
        type: integer
        minimum: 1
      fetch:
        description: threads of a checkpoint download
        type: integer
        minimum: 1
      datasets:
        description: threads of an offline dataset job
        type: integer
        minimum: 1
      candidates:
        description: threads of a candidate-pool job
        type: integer
        minimum: 1
      costs:
        description: worker processes of a true-cost job (the pool is executed in forked pieces)
        type: integer
        minimum: 1
  allow_unpinned:
    description: allow downloading a checkpoint whose sha256 is null
    type: boolean
  fetch:
    description: how checkpoints are downloaded
    type: object
    additionalProperties: false
    required: [retries, backoff_s, timeout_s]
    properties:
      retries:
        description: attempts after the first failed one
        type: integer
        minimum: 0
        maximum: 20
      backoff_s:
        description: base of the exponential back-off between attempts, seconds
        type: number
        minimum: 0
      timeout_s:
        description: timeout of one attempt, seconds
        type: number
        exclusiveMinimum: 0
  checkpoints:
    description: checkpoints the fetch rule can download, by name
    type: object
    propertyNames: {pattern: '^[A-Za-z0-9_.-]+$'}
    additionalProperties:
      description: one downloadable checkpoint
      type: object
      additionalProperties: false
      required: [url, sha256]
      properties:
        url:
          description: https://, http:// or file:// URL
          type: string
          pattern: ^(https?|file)://.+
        sha256:
          description: 'the pinned SHA-256 (null: unpinned, refused unless allow_unpinned)'
          type: [string, 'null']
          pattern: ^[0-9a-f]{64}$
        size:
          description: the expected size in bytes, checked before hashing
          type: integer
          minimum: 0
  locks:
    description: folder of the committed test-split locks (locks/<scale>/<env>.json)
    type: string
    minLength: 1
  envs:
    description: environment settings shared by every scale
    type: object
    additionalProperties: false
    required: [horizon, grid_horizon, grid_k, image_size, useful_tau, families]
    properties:
      image_size:
        description: observation size of the offline datasets and local models, pixels
        type: integer
        minimum: 16
        maximum: 512
      horizon:
        description: env steps per candidate (chunks x frameskip)
        type: integer
        minimum: 1
      grid_horizon:
        description: moves per grid candidate (topology stress, uniform protocol)
        type: integer
        minimum: 1
      grid_k:
        description: sub-cells per coarse grid cell along each axis
        type: integer
        minimum: 1
        maximum: 16
      useful_tau:
        description: 'per env: an anchor is useful when max - min true cost over its candidates exceeds
          this'
        type: object
        additionalProperties: false
        propertyNames: {$ref: '#/$defs/env'}
        patternProperties:
          .*:
            description: one env's threshold, in its true cost's units
            type: number
            minimum: 0
      families:
        description: 'per env: candidates per anchor of each candidate family'
        type: object
        additionalProperties: false
        propertyNames: {$ref: '#/$defs/env'}
        patternProperties:
          .*:
            description: one env's families
            type: object
            minProperties: 1
            additionalProperties:
              description: candidates of this family per anchor
              type: integer
              minimum: 1
  scales:
    description: counts per scale (smoke, default, paper); never in code
    type: object
    additionalProperties: false
    required: [smoke, default, paper]
    patternProperties:
      .*:
        description: the counts of one scale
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
              dev_episodes:
                description: development episodes per env (k=1 at the masking budget
                model and oracle): null
                type: object
                additionalProperties:
                  description: one env's development episodes
                  type: integer
                  minimum: 1
              steps:
                description: optimiser steps of the end-to-end JEPA, per env
                type: object
                additionalProperties:
                  description: one env's optimiser steps
                  type: integer
                  minimum: 1
              datasets:
                description: the end-to-end JEPA's own dataset per env
                type: object
                additionalProperties:
                  description: one env's dataset
                  type: object
                  additionalProperties: false
                  required: [trajectories, length]
                  properties:
                    trajectories:
                      description: trajectories
                      type: integer
                      minimum: 2
                    length:
                      description: env steps per trajectory
                      type: integer
                      minimum: 5
          gap:
            description: the closed-loop gap - episodes per closed-loop seed for each planner (raw must
              run at least every other planner's)
            type: object
            additionalProperties: false
            required: [episodes]
            properties:
              episodes:
                description: planner name -> episodes per closed-loop seed
                type: object
                additionalProperties:
                  description: one planner's episodes per seed
                  type: integer
                  minimum: 1
                minProperties: 1
          cadence:
            description: the encoder-swap cadence audit - episode seeds (disjoint from the pools'), episodes
              per seed per env, the CEM budget
            type: object
            additionalProperties: false
            required: [seeds, episodes, planner]
            properties:
              seeds:
                description: 'episode seeds of the cadence audit (at most 10: the seed bootstrap is enumerated
                  exactly)'
                type: array
                items: {type: integer, minimum: 0}
                minItems: 1
                maxItems: 10
                uniqueItems: true
              episodes:
                description: episodes per seed, per env
                type: object
                additionalProperties:
                  description: one env's episodes per seed
                  type: integer
                  minimum: 1
              planner: {$ref: '#/$defs/planner'}
          closed_loop:
            description: episode seeds (disjoint from the pools'), episodes per seed, the first seed's
              sweep of k and the other seeds' k, the CEM budget
            type: object
            additionalProperties: false
            required: [seeds, episodes, sweep_ks, confirm_ks, planner, diagnosis]
            properties:
              diagnosis:
                description: the planning diagnosis - episodes of the first seed re-planned, and the official
                  CEM budget
                type: object
                additionalProperties: false
                required: [episodes, planner]
                properties:
                  episodes:
                    description: episodes of the first seed re-planned
                    type: integer
                    minimum: 1
                  planner: {$ref: '#/$defs/planner'}
              seeds:
                description: episode seeds (disjoint from every pool's seeds)
                type: array
                items: {type: integer, minimum: 0}
                minItems: 1
                uniqueItems: true
              episodes:
                description: episodes per seed
                per closed-loop env: null
                type: object
                additionalProperties:
                  description: one env's episodes per seed
                  type: integer
                  minimum: 1
              sweep_ks:
                description: replan intervals (chunks) of the first seed's sweep
                type: array
                items: {type: integer, minimum: 1}
                minItems: 1
                uniqueItems: true
              confirm_ks:
                description: replan intervals of the other seeds (the paired k=1 / k=6 confirmation)
                type: array
                items: {type: integer, minimum: 1}
                minItems: 2
                uniqueItems: true
              planner: {$ref: '#/$defs/planner'}
          training:
            description: the local models' training budget
            type: object
            additionalProperties: false
            required: [encoder_steps, predictor_epochs, undertraining_epochs, heldout_trajectories]
            properties:
              heldout_trajectories:
                description: trajectories of the development dataset that each undertraining budget's
                  held-out loss is measured on (a random stream of its own, never scored)
                type: integer
                minimum: 1
              undertraining_epochs:
                description: predictor epochs of the undertraining control (besides predictor_epochs),
                  one list for every env or one per sweep env
                type: [array, object]
                uniqueItems: true
                items: {type: integer, minimum: 1}
                additionalProperties: false
                required: [pusht, metaworld]
                properties:
                  pusht: {$ref: '#/$defs/epoch_list'}
                  metaworld: {$ref: '#/$defs/epoch_list'}
              encoder_steps:
                description: optimiser steps of each local encoder's pre-training
                type: integer
                minimum: 1
              predictor_epochs:
                description: predictor epochs of the audited local models, one count for every env or
                  one per env (set by the undertraining table)
                type: [integer, object]
                minimum: 1
                additionalProperties: false
                required: [pointmaze, wall, pusht, metaworld]
                properties:
                  pointmaze: {$ref: '#/$defs/epochs'}
                  wall: {$ref: '#/$defs/epochs'}
                  pusht: {$ref: '#/$defs/epochs'}
                  metaworld: {$ref: '#/$defs/epochs'}
          datasets:
            description: the offline datasets of the local models, per env
            type: object
            additionalProperties: false
            propertyNames: {enum: [pointmaze, wall, pusht, metaworld]}
            patternProperties:
              .*:
                description: one env's dataset
                type: object
                additionalProperties: false
                required: [trajectories, length]
                properties:
                  trajectories:
                    description: trajectories
                    type: integer
                    minimum: 1
                  length:
                    description: env steps per trajectory (a multiple of frameskip)
                    type: integer
                    minimum: 5
                    multipleOf: 5
          pools:
            description: 'per env and split: the candidate pools'
            type: object
            additionalProperties: false
            propertyNames: {$ref: '#/$defs/env'}
            patternProperties:
              .*:
                description: one env's pools, by split
                type: object
                additionalProperties: false
                propertyNames: {enum: [train, val, test]}
                patternProperties:
                  .*:
                    description: one split's pool
                    type: object
                    additionalProperties: false
                    required: [seeds, anchors]
                    properties:
                      seeds:
                        description: pool seeds (disjoint across splits; FourRooms seeds also pick the
                          door layout)
                        type: array
                        minItems: 1
                        uniqueItems: true
                        items: {type: integer, minimum: 0}
                      anchors:
                        description: anchors per pool seed
                        type: integer
                        minimum: 1
  lewm:
    description: the end-to-end JEPA in LeWorldModel's recipe (arcbench.models.lewm) - its dims, optimiser,
      unroll length, SIGReg and the development episodes used to choose them
    type: object
    additionalProperties: false
    required: [arch, batch, lr, rollout_steps, sigreg, val_fraction, dev_seed]
    properties:
      arch:
        description: the model's dims
        type: object
        additionalProperties: false
        required: [channels, hidden, latent, pred_hidden, pred_depth]
        properties:
          channels:
            description: channels of the strided-CNN encoder's layers
            type: array
            items: {type: integer, minimum: 1}
            minItems: 1
          hidden:
            description: width of the encoder's global feature
            type: integer
            minimum: 1
          latent:
            description: latent dim after the projector
            type: integer
            minimum: 1
          pred_hidden:
            description: hidden width of the predictor MLP
            type: integer
            minimum: 1
          pred_depth:
            description: hidden layers of the predictor MLP
            type: integer
            minimum: 1
          history:
            description: chunks the predictor reads - the current one and history - 1 executed
              before it, padded with invalid slots where there are fewer (1 = none)
            type: integer
            minimum: 1
      batch:
        description: windows per optimiser step
        type: integer
        minimum: 2
      lr:
        description: AdamW learning rate
        type: number
        exclusiveMinimum: 0
      rollout_steps:
        description: chunks of the autoregressive unroll in the prediction loss
        type: integer
        minimum: 1
      sigreg:
        description: the SIGReg regulariser (Epps-Pulley statistic on random projections)
        type: object
        additionalProperties: false
        required: [weight, projections, knots]
        properties:
          weight:
            description: weight of SIGReg beside the prediction loss
            type: number
            minimum: 0
          projections:
            description: random directions per step
            type: integer
            minimum: 1
          knots:
            description: trapezoid knots of the Epps-Pulley integral
            type: integer
            minimum: 3
      val_fraction:
        description: share of trajectories held out for the prediction errors in training.json
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
      dev_seed:
        description: the development episodes' seed
        for model selection (disjoint from every pool and closed-loop seed): null
        type: integer
        minimum: 0
  local_models:
    description: the JEPA-WM-layout stand-ins trained in the DAG
    type: object
    additionalProperties: false
    required: [variant, encoder, predictor, encoder_lr, encoder_batch, predictor_lr, predictor_batch,
      hist, rollout_steps]
    properties:
      variant:
        description: the backbone of the audited local model (the encoder swap trains all three)
        enum: [dinov2, vjepa, random]
      encoder:
        description: the DINOv2-class ViT encoder's dims
        type: object
        additionalProperties: false
        required: [patch_size, embed_dim, depth, num_heads, mlp_ratio]
        properties:
          patch_size:
            description: patch size, pixels
            type: integer
            minimum: 1
          embed_dim:
            description: token width
            type: integer
            minimum: 8
            maximum: 128
          depth:
            description: transformer blocks
            type: integer
            minimum: 1
            maximum: 4
          num_heads:
            description: attention heads
            type: integer
            minimum: 1
          mlp_ratio:
            description: MLP width / token width
            type: number
            exclusiveMinimum: 0
      predictor: {$ref: '#/$defs/predictor'}
      encoder_lr:
        description: encoder pre-training learning rate
        type: number
        exclusiveMinimum: 0
      encoder_batch:
        description: encoder pre-training batch
        type: integer
        minimum: 1
      predictor_lr:
        description: predictor learning rate, one for every env or one per env (chosen with its
          epochs on development data)
        type: [number, object]
        exclusiveMinimum: 0
        additionalProperties: false
        required: [pointmaze, wall, pusht, metaworld]
        properties:
          pointmaze: {$ref: '#/$defs/learning_rate'}
          wall: {$ref: '#/$defs/learning_rate'}
          pusht: {$ref: '#/$defs/learning_rate'}
          metaworld: {$ref: '#/$defs/learning_rate'}
      predictor_batch:
        description: predictor batch (windows)
        type: integer
        minimum: 1
      hist:
        description: context frames of a training window
        type: integer
        minimum: 1
      rollout_steps:
        description: steps of the rollout loss beside teacher forcing
        type: integer
        minimum: 1
  scoring:
    description: how candidates are scored
    type: object
    additionalProperties: false
    required: [envs, splits, scorers, batch, alpha, ctxt_window]
    properties:
      envs:
        description: envs whose pools are scored
        type: array
        items: {enum: [pusht, metaworld, pointmaze, wall]}
        uniqueItems: true
      splits:
        description: splits scored
        type: array
        items: {enum: [train, val, test]}
        uniqueItems: true
      scorers:
        description: the latent objectives written per score job
        type: array
        items: {enum: [official_l2, l1, repr_sim, visual_l2]}
        uniqueItems: true
        minItems: 1
      batch:
        description: candidates per batched unroll
        type: integer
        minimum: 1
      alpha:
        description: proprio weight of the objectives
        type: number
        minimum: 0
      ctxt_window:
        description: context frames the predictor sees
        type: integer
        minimum: 1
  cost_sensitivity:
    description: the official evaluation's true cost beside ours (cost_definition_sensitivity table)
    type: object
    additionalProperties: false
    required: [useful_tau]
    properties:
      useful_tau:
        description: 'per env: the useful threshold in the official cost''s units'
        type: object
        additionalProperties: false
        required: [pointmaze, wall, pusht, metaworld]
        patternProperties:
          .*:
            description: one env's threshold
            type: number
            minimum: 0
  audits:
    description: bootstrap settings of every audit summary
    type: object
    additionalProperties: false
    required: [level, resamples]
    properties:
      level:
        description: confidence level
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
      resamples:
        description: bootstrap resamples
        type: integer
        minimum: 100
  probe:
    description: the localizability probe (Table 4)
    type: object
    additionalProperties: false
    required: [envs, grid, hard, rerun_seeds]
    properties:
      envs:
        description: envs probed
        type: array
        items: {enum: [pointmaze, wall]}
        minItems: 1
      grid:
        type: object
        description: 'probe families -> {hyperparameter: [values]}, all selected on val'
        additionalProperties: false
        minProperties: 1
        properties:
          extra_trees:
            description: extremely randomized trees
            type: object
            additionalProperties: false
            required: [n_estimators, min_samples_leaf]
            properties:
              n_estimators:
                description: trees
                type: array
                items: {type: integer, minimum: 1}
                minItems: 1
              min_samples_leaf:
                description: minimum samples per leaf
                type: array
                items: {type: integer, minimum: 1}
                minItems: 1
          knn:
            description: k nearest neighbours
            type: object
            additionalProperties: false
            required: [k]
            properties:
              k:
                description: neighbours
                type: array
                items: {type: integer, minimum: 1}
                minItems: 1
      hard:
        type: object
        description: per env, the hard-baseline family and its grid (selected on val)
        additionalProperties:
          description: one env's hard baseline
          type: object
          minProperties: 1
          maxProperties: 1
          properties:
            linear_dynamics:
              description: refit linear dynamics (no hyperparameters)
              type: object
              additionalProperties: false
            latent_ridge:
              description: ridge on absolute latent differences
              type: object
              additionalProperties: false
              required: [alpha]
              properties:
                alpha:
                  description: ridge penalties
                  type: array
                  items: {type: number, exclusiveMinimum: 0}
                  minItems: 1
          additionalProperties: false
      rerun_seeds:
        description: seeds of the exact-pipeline re-runs (results/audits/reruns.json)
        type: array
        items: {type: integer, minimum: 0}
        minItems: 1
  budget:
    description: the finite-budget audit (Figure 4)
    type: object
    additionalProperties: false
    required: [envs, sizes, draws, scorers]
    properties:
      envs:
        description: envs audited
        type: array
        items: {enum: [pointmaze, wall]}
        minItems: 1
      sizes:
        description: budgets B (random candidates drawn per anchor)
        type: array
        items: {type: integer, minimum: 1}
        minItems: 1
      draws:
        description: paired draws per anchor and budget
        type: integer
        minimum: 1
      scorers:
        description: scorers compared
        type: array
        items: {type: string}
        minItems: 1
  cadence:
    description: the encoder-swap cadence audit (Table 7, Figure 6); counts per scale in scales.<scale>.cadence
    type: object
    additionalProperties: false
    required: [ks, floor]
    properties:
      ks:
        description: the two replan intervals compared (chunks)
        type: array
        items: {type: integer, minimum: 1}
        minItems: 2
        maxItems: 2
        uniqueItems: true
      floor:
        description: k=1 success below which the k1/k6 ratio is reported as degenerate
        type: number
        minimum: 0
        maximum: 1
  topology:
    description: the wall-straddling topology-stress protocol (envs umaze_straddle, fourrooms_straddle)
    type: object
    additionalProperties: false
    required: [detour_factor, horizon]
    properties:
      detour_factor:
        description: breadth-first / Euclidean distance of start and goal at least this
        type: number
        minimum: 1
      horizon:
        description: moves per candidate (every anchor's geodesic exceeds it)
        type: integer
        minimum: 1
  gap:
    description: the fixed-candidate-to-closed-loop gap (section 5.2); counts per scale in scales.<scale>.gap
    type: object
    additionalProperties: false
    required: [envs, k, planners, probe]
    properties:
      envs:
        description: closed-loop envs with a planar position (state dims 0-1)
        type: array
        items: {enum: [pointmaze, wall]}
        minItems: 1
        uniqueItems: true
      k:
        description: replan interval of the gap's episodes (chunks)
        type: integer
        minimum: 1
      planners:
        description: planner name -> the probe cost's weight (raw must be 0)
        type: object
        required: [raw]
        properties:
          raw:
            description: 'raw CEM: weight 0'
            const: 0
        additionalProperties:
          description: the probe cost's weight of this planner (0 raw CEM, 1 pure probe)
          type: number
          minimum: 0
          maximum: 1
      probe:
        description: the action-only probe's family and hyperparameters (arcbench.probe.models)
        type: object
        required: [family]
  closed_loop:
    description: the closed-loop masking study (Table 6, Figure 5); counts per scale in scales.<scale>.closed_loop
    type: object
    additionalProperties: false
    required: [envs, objective, steps, diagnosis_envs, local_families, objective_families, floors]
    properties:
      local_families:
        description: 'the local model families the closed-loop studies and the diagnosis run under models:
          local (local: the JEPA-WM-layout stand-in; lewm: the end-to-end JEPA; proprio_only: its control
          without the image input, planned with proprio_l2)'
        type: array
        items: {enum: [local, lewm, proprio_only]}
        minItems: 1
        uniqueItems: true
      floors:
        description: floor baselines run on the masking study's episodes (zero action, random actions)
        type: array
        items: {enum: [zero_action, random_action]}
        uniqueItems: true
      objective_families:
        description: 'the local families whose closed loop runs under every objective of the list
          (the others, and the proprio-only control, under the first or their own only)'
        type: array
        items: {enum: [local, lewm]}
        uniqueItems: true
      envs:
        description: envs of the masking study
        type: array
        items: {enum: [pointmaze, wall, pusht, metaworld]}
        minItems: 1
        uniqueItems: true
      objective:
        description: 'the planning objectives of the closed loop: the first is the primary one
          (today''s paths; the gap study, the cadence audit and the paper comparison use it); each
          other one runs the objective families'' episodes, probe, diagnosis and development again'
        type: array
        items: {enum: [official_l2, l1, repr_sim, visual_l2]}
        minItems: 1
        uniqueItems: true
      diagnosis_envs:
        description: envs of the planning diagnosis
        type: array
        items: {enum: [pointmaze, wall, pusht, metaworld]}
        uniqueItems: true
      steps:
        description: env steps of an episode
        per env: null
        type: object
        additionalProperties:
          description: one env's episode length (a multiple of frameskip)
          type: integer
          minimum: 5
          multipleOf: 5
  examples:
    description: the encoder-swap visual examples (Figure 2)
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
          local:
            description: local backbone
            enum: [dinov2, vjepa, random]
          official:
            type: string
            description: a backbone under official.swap.backbones
      frames:
        description: evenly spaced states drawn per rollout
        type: integer
        minimum: 2
      size:
        description: frame size, pixels
        type: integer
        minimum: 16
  plugins:
    description: users' world models, scored and audited by the same rules (arcbench.models.plugins)
    type: object
    propertyNames: {pattern: '^[A-Za-z0-9_]+$'}
    additionalProperties:
      description: one plug-in, scored as model plugin_<name>
      type: object
      additionalProperties: false
      required: [factory]
      properties:
        kind:
          enum: [latent, scorer]
          default: latent
          description: 'latent (default): a LatentWorldModel; scorer: a CandidateScorer'
        factory:
          description: module:function that builds the model
          type: string
          pattern: ^[A-Za-z_][A-Za-z0-9_.]*:[A-Za-z_][A-Za-z0-9_]*$
        path:
          type: string
          description: folder prepended to sys.path (relative to the checkout)
        args:
          type: object
          description: keyword arguments of the factory
        closed_loop:
          type: boolean
          description: 'a latent plug-in the CEM planner drives: closed-loop masking rows'
        inputs:
          description: files the DAG provides, passed to the factory by key ({env} is filled in)
          type: object
          additionalProperties:
            description: a results path template
            type: string
  official:
    description: the released checkpoints and their dims (docs/official-mode.md)
    type: object
    additionalProperties: false
    required: [encoder, image_size, predictor, envs, swap]
    properties:
      encoder:
        description: the released DINOv2 ViT-S/14
        type: object
        additionalProperties: false
        required: [checkpoint, img_size, patch_size, embed_dim, depth, num_heads, mlp_ratio]
        properties:
          checkpoint:
            description: its checkpoints entry
            type: string
          img_size:
            description: the size its position table was built for
            type: integer
            minimum: 1
          patch_size:
            description: patch size
            type: integer
            minimum: 1
          embed_dim:
            description: token width
            type: integer
            minimum: 1
          depth:
            description: transformer blocks
            type: integer
            minimum: 1
          num_heads:
            description: attention heads
            type: integer
            minimum: 1
          mlp_ratio:
            description: MLP width / token width
            type: number
            exclusiveMinimum: 0
      image_size:
        description: frames handed to the released encoder, pixels
        type: integer
        minimum: 1
      predictor: {$ref: '#/$defs/predictor'}
      envs:
        description: 'per env: the released predictor and its normalisation statistics'
        type: object
        additionalProperties: false
        propertyNames: {enum: [pusht, metaworld, pointmaze, wall]}
        patternProperties:
          .*:
            description: one env
            type: object
            additionalProperties: false
            required: [checkpoint, data_stats]
            properties:
              checkpoint:
                description: its checkpoints entry
                type: string
              data_stats:
                description: 'the released DATA_STATS per env-action and proprio dim (null: refused when
                  scored)'
                type: object
                additionalProperties: false
                required: [action_mean, action_std, proprio_mean, proprio_std]
                patternProperties:
                  .*:
                    description: one statistic, one value per dim
                    type: [array, 'null']
                    items: {type: number}
      swap:
        description: the official encoder swap - released frozen encoders under DINO-WM predictors trained
          in the DAG
        type: object
        additionalProperties: false
        required: [image_size, encode_batch, predictor, backbones]
        properties:
          image_size:
            description: frames rendered for the swap, pixels
            type: integer
            minimum: 1
          encode_batch:
            description: frames per encoder call
            type: integer
            minimum: 1
          predictor:
            description: the DINO-WM predictor trained on each backbone
            type: object
            additionalProperties: false
            required: [depth, num_heads, dim_head, mlp_dim, num_frames, proprio_emb_dim, action_emb_dim]
            properties:
              depth:
                description: transformer blocks
                type: integer
                minimum: 1
              num_heads:
                description: attention heads
                type: integer
                minimum: 1
              dim_head:
                description: width per head
                type: integer
                minimum: 1
              mlp_dim:
                description: MLP width
                type: integer
                minimum: 1
              num_frames:
                description: frames in the predictor's window
                type: integer
                minimum: 2
              proprio_emb_dim:
                description: proprio embedding width
                type: integer
                minimum: 1
              action_emb_dim:
                description: action embedding width
                type: integer
                minimum: 1
          backbones:
            description: released encoders by their checkpoints entry, with their dims
            type: object
            minProperties: 1
            additionalProperties:
              description: one released encoder's dims
              oneOf:
              - type: object
                additionalProperties: false
                required: [family, img_size, patch_size, embed_dim, depth, num_heads, mlp_ratio]
                properties:
                  family:
                    description: dinov2
                    const: dinov2
                  img_size:
                    description: the size its position table was built for
                    type: integer
                    minimum: 1
                  patch_size:
                    description: patch size
                    type: integer
                    minimum: 1
                  embed_dim:
                    description: token width
                    type: integer
                    minimum: 1
                  depth:
                    description: transformer blocks
                    type: integer
                    minimum: 1
                  num_heads:
                    description: attention heads
                    type: integer
                    minimum: 1
                  mlp_ratio:
                    description: MLP width / token width
                    type: number
                    exclusiveMinimum: 0
              - type: object
                additionalProperties: false
                required: [family, version, embed_dim, depth, num_heads, mlp_hidden, img_size, num_frames,
                  normalize_reps, input_size]
                properties:
                  family:
                    description: vjepa
                    const: vjepa
                  version:
                    description: V-JEPA 1 or 2
                    enum: [1, 2]
                  embed_dim:
                    description: token width
                    type: integer
                    minimum: 1
                  depth:
                    description: transformer blocks
                    type: integer
                    minimum: 1
                  num_heads:
                    description: attention heads
                    type: integer
                    minimum: 1
                  mlp_hidden:
                    description: MLP width
                    type: integer
                    minimum: 1
                  img_size:
                    description: the build size of its positions
                    type: integer
                    minimum: 16
                  num_frames:
                    description: frames of its build clip
                    type: integer
                    minimum: 2
                  normalize_reps:
                    description: layer-normalise the output tokens (ViT-g)
                    type: boolean
                  input_size:
                    description: each frame is resized to this before encoding
                    type: integer
                    minimum: 16
$defs:
  epochs:
    description: this env's predictor epochs
    type: integer
    minimum: 1
  learning_rate:
    description: this env's predictor learning rate
    type: number
    exclusiveMinimum: 0
  epoch_list:
    description: predictor epoch counts
    type: array
    uniqueItems: true
    items: {type: integer, minimum: 1}
  planner:
    description: a CEM budget
    type: object
    additionalProperties: false
    required: [iterations, samples, elites, horizon]
    properties:
      iterations:
        description: CEM iterations per plan
        type: integer
        minimum: 1
      samples:
        description: samples per iteration
        type: integer
        minimum: 2
      elites:
        description: elites per iteration
        type: integer
        minimum: 2
      horizon:
        description: planning horizon, chunks
        type: integer
        minimum: 1
      var_scale:
        description: initial standard deviation in normalised action units
        type: number
        exclusiveMinimum: 0
  predictor:
    description: an AdaLN predictor's dims
    type: object
    additionalProperties: false
    required: [pred_dim, proprio_emb_dim, depth, num_heads, mlp_ratio]
    properties:
      pred_dim:
        description: visual width inside the predictor
        type: integer
        minimum: 1
      proprio_emb_dim:
        description: proprio embedding width
        type: integer
        minimum: 1
      depth:
        description: transformer blocks
        type: integer
        minimum: 1
      num_heads:
        description: attention heads
        type: integer
        minimum: 1
      mlp_ratio:
        description: MLP width / width
        type: number
        exclusiveMinimum: 0
  env:
    description: an env name
    enum: [pointmaze, wall, pusht, metaworld, umaze, fourrooms, umaze_straddle, fourrooms_straddle]
