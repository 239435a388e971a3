"""The first-plan Mirage probe of closed-loop episodes (a diagnostic: it executes candidates in
the simulator for their true costs by design, and says so in its table's scorer class).

For every episode of the study, at its start state and goal, a fixed candidate set drawn from
the env's pool families (as the fixed-candidate audits) is executed in the simulator and scored
by the model's planning objective; the top-1 regret of that ranking is the episode's prior
Mirage regret: how wrong the model's first plan would be among fixed alternatives.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from arcbench.audit.cost_definitions import official_costs
from arcbench.audit.metrics import joined, per_anchor
from arcbench.envs.base import Env
from arcbench.formats import tables
from arcbench.models import scorers
from arcbench.models.world_model import WorldModel
from arcbench.planning.study import StudySpec, episode_anchor
from arcbench.pools.candidates import PoolSpec, build_pool, pool_tables
from arcbench.pools.execution import execute_pool


def first_plan_probe(
    model: WorldModel,
    env_factory: Callable[[int], Env],
    spec: StudySpec,
    pool: dict[str, Any],
    root_seed: int,
    name: str,
    batch: int = 32,
) -> tuple[bytes, bytes]:
    """The probe table of every episode (seed, episode): its prior Mirage regret and whether
    its candidates' costs spread (`useful`, tau from `pool`); and the same under the official
    evaluation's cost (`arcbench.audit.cost_definitions`, its tau `official_tau`), a
    sensitivity of the enrichment kept in a table of its own so the first keeps its bytes.
    `pool` holds the families, the horizon and both taus of the env's fixed pools; `name` is
    the model's name in the workflow."""
    pool_spec = PoolSpec(
        spec.env,
        "test",
        spec.seeds,
        spec.episodes,
        tuple(pool["families"].items()),
        pool["horizon"],
    )

    def anchor_of(env: Env, seed: int, i: int):
        return episode_anchor(env, root_seed, seed, i, spec.steps)

    built = build_pool(env_factory, pool_spec, root_seed, anchor_of=anchor_of)
    env = env_factory(spec.seeds[0])
    anchors, candidates = (
        pq.read_table(io.BytesIO(b)) for b in pool_tables(built, pool_spec, env.action_dim)
    )
    costs = pq.read_table(io.BytesIO(execute_pool(env_factory, anchors, candidates, pool["tau"])))
    scorer = scorers.get(spec.objective)
    values = scorers.score_with_model(model, env, anchors, candidates, [scorer], batch)
    scores = pa.table(
        {
            "anchor_id": candidates.column("anchor_id"),
            "cand_id": candidates.column("cand_id"),
            "score": values[scorer.name],
        }
    )
    official = pq.read_table(
        io.BytesIO(official_costs(spec.env, anchors, costs, pool["official_tau"]))
    ).rename_columns(["anchor_id", "cand_id", "true_cost", "useful"])
    return (
        _probe_table(spec, name, scores, costs, {}),
        _probe_table(spec, name, scores, official, {"cost_definition": "official"}),
    )


def _probe_table(
    spec: StudySpec, name: str, scores: pa.Table, costs: pa.Table, definition: dict[str, str]
) -> bytes:
    """The probe table of the model's first-plan scores against one true cost's table."""
    per = per_anchor(joined(scores, costs, f"first-plan probe of {spec.env}"))
    ids = per["anchor_id"].to_numpy()
    return tables.to_bytes(
        "mirage_probe",
        {
            "env": [spec.env] * len(per),
            "model": [name] * len(per),
            "seed": [spec.seeds[a // spec.episodes] for a in ids],
            "episode": [int(a % spec.episodes) for a in ids],
            "prior_regret": per["top1_regret"].to_numpy(),
            "useful": per["useful"].to_numpy(),
        },
        metadata={"scorer_class": "diagnostic", "scorer": spec.objective, **definition},
    )
