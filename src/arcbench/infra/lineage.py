"""Lineage: for any artifact, which job made it, from what, with which code, down to sources.

A walk from an output's hash to its record (`arcbench.infra.records`), to the hashes of its
inputs, to their records, down to sources (checkpoint URLs, committed files such as the config);
`arcbench prov PATH` prints it as a tree, JSON or Graphviz.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from arcbench.infra.errors import NotAnArtifact
from arcbench.infra.records import Records
from arcbench.infra.store import Store, sha256_file


def lineage(store: Store, path: str | os.PathLike[str]) -> dict[str, Any]:
    """The lineage tree of a workflow artifact, as nested dicts (artifact -> job -> inputs)."""
    records = Records(store)
    target = Path(path)
    if not target.is_file():
        raise NotAnArtifact(f"{path}: no such file")
    sha = sha256_file(target)
    if not records.producers(sha):
        raise NotAnArtifact(
            f"{path}: not a workflow artifact (sha256 {sha} has no run record in store {store.root}); "
            "it was not produced by this workflow, or it was changed after it was produced"
        )
    return _node(records, str(path), sha, {})


def _node(records: Records, path: str, sha: str, seen: dict[str, dict[str, Any]]) -> dict[str, Any]:
    producers = records.producers(sha)
    node: dict[str, Any] = {"path": path, "sha256": sha, "in_store": records.store.has(sha)}
    if not producers:
        node["job"] = None  # a source: committed file or external input
        return node
    rec_sha, record = next(
        ((s, r) for s, r in producers if any(o["path"] == path for o in r["outputs"])), producers[0]
    )
    if rec_sha in seen:
        node["job"] = {
            "record": rec_sha,
            "rule": record["rule"],
            "wildcards": record["wildcards"],
            "repeated": True,
        }
        return node
    job_info = {
        "record": rec_sha,
        **{
            k: record[k]
            for k in ("rule", "wildcards", "code", "git", "packages", "start", "end", "sources")
        },
    }
    job_info["environment_lock_sha256"] = record["environment_lock_sha256"]
    job_info["host"] = record.get("host")  # records from before it have none
    seen[rec_sha] = job_info
    job_info["inputs"] = [_node(records, i["path"], i["sha256"], seen) for i in record["inputs"]]
    node["job"] = job_info
    return node


def format_tree(tree: dict[str, Any]) -> str:
    """Human-readable lineage, one artifact or job per line."""
    lines: list[str] = []

    def artifact(node: dict[str, Any], prefix: str, last: bool, top: bool) -> None:
        branch = "" if top else ("└─ " if last else "├─ ")
        lines.append(f"{prefix}{branch}{node['path']}  sha256:{node['sha256'][:16]}")
        child_prefix = prefix + ("" if top else ("   " if last else "│  "))
        job_info = node["job"]
        if job_info is None:
            lines.append(f"{child_prefix}   (source file)")
            return
        wc = " ".join(f"{k}={v}" for k, v in job_info["wildcards"].items())
        if job_info.get("repeated"):
            lines.append(f"{child_prefix}   <- {job_info['rule']} [{wc}] (shown above)")
            return
        git = job_info["git"]
        commit = (git["commit"] or "no-git")[:10] + (" dirty" if git["dirty"] else "")
        host = job_info.get("host") or {}
        where = (
            f" on SLURM job {host['slurm_job']} ({host['node']})" if host.get("slurm_job") else ""
        )
        lines.append(
            f"{child_prefix}   <- rule {job_info['rule']} [{wc}] code {str(job_info['code'])[:12]} git {commit}{where}"
        )
        pkgs = " ".join(f"{k}={v}" for k, v in job_info["packages"].items() if v)
        lines.append(f"{child_prefix}      packages: {pkgs}")
        for src in job_info["sources"]:
            lines.append(f"{child_prefix}      source: {src.get('url')} sha256:{src.get('sha256')}")
        kids = job_info["inputs"]
        for i, kid in enumerate(kids):
            artifact(kid, child_prefix + "   ", i == len(kids) - 1, False)

    artifact(tree, "", True, True)
    return "\n".join(lines)


def format_dot(tree: dict[str, Any]) -> str:
    """Graphviz: artifacts as boxes, jobs as ellipses, edges in the direction data flowed."""
    lines = ["digraph lineage {", "  rankdir=BT;"]
    done: set[str] = set()

    def visit(node: dict[str, Any]) -> str:
        art = f"a_{node['sha256'][:16]}"
        if art not in done:
            done.add(art)
            lines.append(f'  {art} [shape=box,label="{node["path"]}\\n{node["sha256"][:12]}"];')
        job_info = node["job"]
        if job_info is not None:
            jid = f"j_{job_info['record'][:16]}"
            lines.append(f"  {jid} -> {art};")
            if jid not in done:
                done.add(jid)
                wc = ",".join(f"{k}={v}" for k, v in job_info["wildcards"].items())
                lines.append(f'  {jid} [shape=ellipse,label="{job_info["rule"]}\\n{wc}"];')
                for src in job_info.get("sources", []):
                    sid = f"s_{str(src.get('sha256'))[:16]}"
                    lines.append(f'  {sid} [shape=note,label="{src.get("url")}"];')
                    lines.append(f"  {sid} -> {jid};")
                for kid in job_info.get("inputs", []):
                    lines.append(f"  {visit(kid)} -> {jid};")
        return art

    visit(tree)
    lines.append("}")
    return "\n".join(dict.fromkeys(lines))
