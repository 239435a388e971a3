"""Audits: per-anchor rankability metrics, their statistics and summaries, and the leakage audit."""
