$schema: "https://json-schema.org/draft/2020-12/schema"
description: ARC-Bench workflow configuration
type: object
additionalProperties: false
required: [scale, models, device, seed, store, threads, allow_unpinned, fetch, checkpoints]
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
    required: [fetch]
    properties:
      fetch: {type: integer, minimum: 1}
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
