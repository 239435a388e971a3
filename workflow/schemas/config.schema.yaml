$schema: "https://json-schema.org/draft/2020-12/schema"
description: ARC-Bench workflow configuration
type: object
additionalProperties: false
required: [scale, models, device, seed, store, threads, allow_unpinned, fetch, checkpoints, locks, envs, scales]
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
    required: [fetch, datasets, candidates, costs]
    properties:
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
        required: [pools, datasets]
        properties:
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
$defs:
  env:
    enum: [pointmaze, wall, pusht, metaworld, umaze, fourrooms]
