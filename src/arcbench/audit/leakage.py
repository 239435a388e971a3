"""The leakage audit: no deployable scorer saw a true cost or an executed terminal.

Two independent checks over the run records of the jobs that produced the audited artifacts:

- static: the job's declared inputs (its inputs in the DAG, as recorded) hold no artifact whose
  role it may not read;
- dynamic: the files the job actually opened at the OS level (`arcbench.infra.tracing`, kept in the
  record as `opened`), whichever name they were opened by (a results path or a store object),
  hold none either.

What a job may read is a policy per rule: a deployable score job may read no `costs` artifact at
all (they hold the true costs and the executed terminals); a probe job (the localizability
probe) may read the costs of `train` and `val` only. A job without a policy, or a record without
an OS-level trace, is itself a failure: an audit that cannot look is not a pass.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from arcbench.infra.errors import ArcbenchError
from arcbench.layout import role_of

# rule -> the splits whose `costs` the rule's jobs may read
COSTS_ALLOWED: dict[str, frozenset[str]] = {
    "score": frozenset(),
    "probe_features": frozenset(),
    "probe_select": frozenset({"train", "val"}),
    "probe_evaluate": frozenset({"train", "val"}),
}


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


def _violation(record: dict[str, Any], check: str, entry: dict[str, Any]) -> dict:
    return {
        "job": job_name(record),
        "check": check,
        "file": entry["path"],
        "artifact": entry.get("artifact", entry["path"]),
        "role": entry["role"],
        "env": entry.get("env"),
        "split": entry.get("split"),
    }


def _portable(entry: dict[str, Any]) -> str:
    """A store object's path relative to its store (`store:objects/...`), other paths as is."""
    if entry["via"] != "store":
        return entry["path"]
    parts = entry["path"].split("/")
    return "store:" + "/".join(parts[parts.index("objects") :])


def _forbidden(allowed: frozenset[str], entry: dict[str, Any]) -> bool:
    return entry["role"] in ("costs", "unknown") and entry.get("split") not in allowed


def audit(audited: Iterable[Audited]) -> dict[str, Any]:
    """The audit report; `report["leaks"]` lists every violation (empty when clean).

    Jobs are named by rule and wildcards, never by their run record's hash: a record carries
    its start and end times, and the report must have the same bytes on every rebuild."""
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
        rule = record["rule"]
        if rule not in COSTS_ALLOWED:
            raise LeakDetected(
                f"{item.artifact}: produced by rule '{rule}', which has no leakage policy "
                f"(audited rules: {', '.join(sorted(COSTS_ALLOWED))})"
            )
        if "opened" not in record:
            raise LeakDetected(
                f"{item.artifact}: job {job_name(record)} (record {rec_sha[:16]}) has no OS-level "
                "trace of the files it opened; it must run with the param trace=True"
            )
        allowed = COSTS_ALLOWED[rule]
        declared = [{"path": i["path"], **role_of(i["path"]).as_dict()} for i in record["inputs"]]
        leaks += [_violation(record, "static", e) for e in declared if _forbidden(allowed, e)]
        opened = record["opened"]
        leaks += [_violation(record, "dynamic", e) for e in opened if _forbidden(allowed, e)]
        jobs[rec_sha] = {
            "job": job_name(record),
            "costs_allowed_splits": sorted(allowed),
            "artifacts": [item.artifact],
            "declared_inputs": declared,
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


def describe(leaks: list[dict[str, Any]]) -> str:
    """One line per leak: the job, the check that caught it, the file and what it is."""
    return "\n".join(
        f"leak ({v['check']}): job {v['job']} read {v['file']}"
        + (f" (= {v['artifact']})" if v["artifact"] != v["file"] else "")
        + f", the {v['role']} of {v['env']}/{v['split']}"
        for v in leaks
    )
