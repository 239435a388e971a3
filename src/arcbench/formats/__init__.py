"""Artifact formats: the declared parquet schemas and deterministic `.npz` bytes."""
