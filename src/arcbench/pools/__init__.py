"""Candidate pools: offline datasets, anchors and candidates, true costs by execution, locks."""
