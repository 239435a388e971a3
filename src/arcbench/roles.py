"""Artifact roles: what a workflow file *is*, read off its path in the results layout.

The leakage audit needs to know, for every file a job opened, whether it was a pool's executed
costs (which hold the true costs and the executed terminals), a candidate pool, a model, and so
on. The layout is fixed by the rules (`workflow/rules/*.smk`), so the path is enough; a store
object is first resolved to the results path it was written as (see `arcbench.tracing`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

_PATTERNS = (
    ("costs", re.compile(r"results/candidates/(?P<env>[^/]+)/(?P<split>[^/]+)/costs\.parquet$")),
    (
        "anchors",
        re.compile(r"results/candidates/(?P<env>[^/]+)/(?P<split>[^/]+)/anchors\.parquet$"),
    ),
    (
        "candidates",
        re.compile(r"results/candidates/(?P<env>[^/]+)/(?P<split>[^/]+)/candidates\.parquet$"),
    ),
    ("scores", re.compile(r"results/scores/(?P<env>[^/]+)/(?P<split>[^/]+)/[^/]+/[^/]+\.parquet$")),
    ("model", re.compile(r"results/models/(?P<env>[^/]+)/")),
    ("dataset", re.compile(r"results/datasets/(?P<env>[^/]+)/")),
    ("checkpoint", re.compile(r"resources/checkpoints/")),
    ("probe", re.compile(r"results/probe/(?P<env>[^/]+)/(?P<split>[^/]+)/")),
    ("audit", re.compile(r"results/audits/")),
    ("table", re.compile(r"results/tables/")),
)


@dataclass(frozen=True)
class Role:
    """The kind of an artifact and, where the path says, its env and split."""

    kind: str
    env: str | None = None
    split: str | None = None

    def as_dict(self) -> dict[str, str | None]:
        return {"role": self.kind, "env": self.env, "split": self.split}


def role_of(path: str) -> Role:
    """The role of a workflow path (`other` for anything outside the layout)."""
    for kind, pattern in _PATTERNS:
        match = pattern.search(path)
        if match:
            groups = match.groupdict()
            return Role(kind, groups.get("env"), groups.get("split"))
    return Role("other")
