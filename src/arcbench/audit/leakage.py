"""The leakage audit: no deployable scorer saw a true cost or an executed terminal.

Fail-closed, over the run records of the jobs that produced the audited artifacts, and over
what those jobs read - their declared inputs and every file they opened at the OS level
(`arcbench.infra.tracing`, kept in the record as `opened`), by whatever name:

- allow-list: each rule has a policy naming the artifact roles its jobs may read; a file of any
  other role - a path outside the results layout, an unknown store object, a file in the temp
  dir or loose in the working directory - fails the audit. The interpreter, the OS, the code and
  the store's own lock and temp files are recognised explicitly by the trace (not by omission);
- by content: a file whose bytes are those of a costs artifact is costs, whatever its path (a
  renamed copy in `results/` or `/tmp`);
- by lineage: an artifact made by a job that read the costs of split S - or read an artifact so
  tainted - is tainted for S (a helper rule that converts costs to CSV taints the CSV); reading a
  taint the policy does not allow is a leak, named with the path it came through.

What a job may read is its rule's policy: a deployable score job may read no `costs` at all (they
hold the true costs and the executed terminals); a probe job (the localizability probe) may read
the costs of `train` and `val` only, the closed-loop gap's probe jobs those of `train` only. A
job without a policy, or a record without an OS-level trace, is itself a failure: an audit that
cannot look is not a pass.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from arcbench.infra.errors import ArcbenchError
from arcbench.infra.records import Records
from arcbench.infra.tracing import ALWAYS_ALLOWED
from arcbench.layout import role_of


@dataclass(frozen=True)
class Policy:
    """What one rule's jobs may read: artifact roles, and the splits whose costs (directly or
    through lineage) they may see."""

    roles: frozenset[str]
    costs: frozenset[str] = frozenset()


_POOL_AND_MODEL = frozenset({"anchors", "candidates", "model", "checkpoint"})
_PROBE = frozenset({"anchors", "candidates", "probe"})
POLICIES: dict[str, Policy] = {
    "score": Policy(_POOL_AND_MODEL),
    "score_plugin": Policy(_POOL_AND_MODEL),  # a plug-in that scores candidates itself
    "probe_features": Policy(_POOL_AND_MODEL),
    "probe_select": Policy(_PROBE, frozenset({"train", "val"})),
    "probe_evaluate": Policy(_PROBE | {"registry"}, frozenset({"train", "val"})),
    # the planner in the loop: the model and the simulator (code), never a pool or its costs
    "masking_episodes": Policy(frozenset({"model", "checkpoint"})),
    "masking_episodes_objective": Policy(frozenset({"model", "checkpoint"})),  # a further objective
    "cadence_episodes": Policy(frozenset({"model", "checkpoint"})),
    # the closed-loop gap: the action-only probe is fitted on train prefixes, executed and
    # checked against the train costs; its planners read that data and the model, never val/test
    "gap_probe": Policy(frozenset({"anchors", "candidates"}), frozenset({"train"})),
    "gap_episodes": Policy(frozenset({"model", "checkpoint", "probe"}), frozenset({"train"})),
}
COSTS_RULE = "candidate_costs"


class LeakDetected(ArcbenchError):
    """A job read (or declared) an artifact its policy forbids; the message names job and file."""


@dataclass(frozen=True)
class Audited:
    """One audited artifact and the record of the job that produced it."""

    artifact: str
    record_sha: str
    record: dict[str, Any]
    scorer_class: str | None = None


def job_name(record: dict[str, Any]) -> str:
    wildcards = ",".join(f"{k}={v}" for k, v in record["wildcards"].items())
    return f"{record['rule']}[{wildcards}]"


class Lineage:
    """Which costs every artifact descends from, read off the run records: the costs artifacts
    by hash (so a copy is recognised by its bytes) and, for any hash, the costs splits in its
    lineage with the path each came through."""

    def __init__(self, records: Records) -> None:
        self.records = records
        self.costs: dict[str, tuple[str, str | None]] = {}  # sha -> (costs path, split)
        for _, record in records.latest():
            if record["rule"] == COSTS_RULE:
                for out in record["outputs"]:
                    self.costs[out["sha256"]] = (out["path"], role_of(out["path"]).split)
        self._memo: dict[str, dict[str, list[str]]] = {}

    def taint(self, sha: str | None) -> dict[str, list[str]]:
        """split -> the chain of paths from this artifact back to that split's costs."""
        if sha is None:
            return {}
        if sha in self._memo:
            return self._memo[sha]
        self._memo[sha] = {}  # a cycle cannot add taint
        found: dict[str, list[str]] = {}
        if sha in self.costs:
            path, split = self.costs[sha]
            found[str(split)] = [path]
        for _, record in self.records.producers(sha):
            out = next((o["path"] for o in record["outputs"] if o["sha256"] == sha), "?")
            for read in [*record["inputs"], *record.get("opened", [])]:
                for split, chain in self.taint(read.get("sha256")).items():
                    found.setdefault(split, [f"{out} (rule {record['rule']})", *chain])
        self._memo[sha] = found
        return found


def _violation(record: dict[str, Any], check: str, entry: dict[str, Any], **extra: Any) -> dict:
    return {
        "job": job_name(record),
        "check": check,
        "file": _portable(entry),
        "artifact": entry.get("artifact", entry["path"]),
        "role": entry["role"],
        "env": entry.get("env"),
        "split": entry.get("split"),
        **extra,
    }


def _portable(entry: dict[str, Any]) -> str:
    """A store object's path relative to its store (`store:objects/...`), other paths as is."""
    if entry.get("via") != "store":
        return entry["path"]
    parts = entry["path"].split("/")
    return "store:" + "/".join(parts[parts.index("objects") :])


def check_read(
    record: dict[str, Any], policy: Policy, entry: dict[str, Any], check: str, lineage: Lineage
) -> list[dict[str, Any]]:
    """Every violation one read (a declared input or an opened file) commits under `policy`."""
    found = []
    role = entry["role"]
    if role == "costs":
        if entry.get("split") not in policy.costs:
            found.append(_violation(record, check, entry))
    elif role not in ALWAYS_ALLOWED and role not in policy.roles:
        found.append(_violation(record, "allow-list", entry))
    copied = lineage.costs.get(entry.get("sha256") or "")
    if copied and role != "costs" and copied[1] not in policy.costs:
        costs_path, split = copied
        found.append(
            _violation(record, "content", entry, role="costs", split=split, via=[costs_path])
        )
    for split, chain in sorted(lineage.taint(entry.get("sha256")).items()):
        if split not in policy.costs and role != "costs" and not copied:
            found.append(_violation(record, "lineage", entry, role="costs", split=split, via=chain))
    return found


def audit(audited: Iterable[Audited], records: Records) -> dict[str, Any]:
    """The audit report; `report["leaks"]` lists every violation (empty when clean).

    Jobs are named by rule and wildcards, never by their run record's hash: a record carries
    its start and end times, and the report must have the same bytes on every rebuild."""
    lineage = Lineage(records)
    jobs: dict[str, dict[str, Any]] = {}
    leaks: list[dict[str, Any]] = []
    diagnostic: set[str] = set()
    for item in audited:
        record, rec_sha = item.record, item.record_sha
        if item.scorer_class == "diagnostic":
            diagnostic.add(item.artifact)
            continue
        if item.scorer_class not in (None, "deployable"):
            raise LeakDetected(
                f"{item.artifact}: scorer class '{item.scorer_class}' in an audited deployable "
                "set; oracle tables are kept out of every deployable table"
            )
        if rec_sha in jobs:
            jobs[rec_sha]["artifacts"].append(item.artifact)
            continue
        policy = _policy(item)
        declared = [
            {"path": i["path"], "sha256": i.get("sha256"), **role_of(i["path"]).as_dict()}
            for i in record["inputs"]
        ]
        opened = record["opened"]
        for entry in declared:
            leaks += check_read(record, policy, entry, "static", lineage)
        for entry in opened:
            leaks += check_read(record, policy, entry, "dynamic", lineage)
        jobs[rec_sha] = {
            "job": job_name(record),
            "costs_allowed_splits": sorted(policy.costs),
            "roles_allowed": sorted(policy.roles),
            "artifacts": [item.artifact],
            "declared_inputs": [{k: v for k, v in e.items() if k != "sha256"} for e in declared],
            "opened": sorted(
                ({**e, "path": _portable(e)} for e in opened), key=lambda e: e["path"]
            ),
        }
    return {
        "ok": not leaks,
        "leaks": leaks,
        "jobs": sorted(jobs.values(), key=lambda j: j["job"]),
        "diagnostic_tables": sorted(diagnostic),
        "checked_jobs": len(jobs),
        "opened_artifacts": sum(len(j["opened"]) for j in jobs.values()),
    }


def _policy(item: Audited) -> Policy:
    """The policy of the job behind an audited artifact; no policy or no trace is a failure."""
    record = item.record
    if record["rule"] not in POLICIES:
        raise LeakDetected(
            f"{item.artifact}: produced by rule '{record['rule']}', which has no leakage policy "
            f"(audited rules: {', '.join(sorted(POLICIES))})"
        )
    if "opened" not in record:
        raise LeakDetected(
            f"{item.artifact}: job {job_name(record)} (record {item.record_sha[:16]}) has no "
            "OS-level trace of the files it opened; it must run with the param trace=True"
        )
    return POLICIES[record["rule"]]


def describe(leaks: list[dict[str, Any]]) -> str:
    """One line per leak: the job, the check that caught it, the file, what it is and the path
    the costs came through."""
    return "\n".join(
        f"leak ({v['check']}): job {v['job']} read {v['file']}"
        + (f" (= {v['artifact']})" if v["artifact"] and v["artifact"] != v["file"] else "")
        + f", the {v['role']} of {v['env'] or '?'}/{v['split']}"
        + (f" via {' <- '.join(v['via'])}" if v.get("via") else "")
        for v in leaks
    )
