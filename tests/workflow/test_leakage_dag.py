"""The leakage audit in the real DAG: the smoke build's report is clean and complete, every
table traces to it, and a scorer edited to read held-out costs stops the tables."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from conftest import Workflow

from arcbench.infra.store import sha256_file


def test_real_pipeline_reports_no_leak(smoke: Workflow) -> None:
    report = json.loads((smoke.workdir / "results/audits/leakage.json").read_text())
    assert report["ok"] and report["leaks"] == []
    logs = smoke.workdir / "logs"
    patterns = ("score/*/*/*.log", "probe_features/*/*.log", "probe_select/*", "probe_evaluate/*")
    patterns += ("masking_episodes/*/*/*.log", "cadence_episodes/*/*/*.log")  # a job per seed
    patterns += ("masking_episodes/*/*/*/*.log",)  # ... and per further objective
    patterns += ("gap_probe/*.log", "gap_episodes/*/*/*.log")
    traced = [log for pattern in patterns for log in logs.glob(pattern)]
    assert report["checked_jobs"] == len(traced) > 0  # every traced job, none skipped
    for job in report["jobs"]:
        if not job["job"].startswith("score["):
            continue
        roles = {e["role"] for e in job["opened"]}
        # what a deployable scorer must read was seen at the OS level, and nothing else
        assert {"anchors", "candidates", "model"} <= roles and "costs" not in roles, job["job"]
        assert not any(p.startswith("/") for p in (e["path"] for e in job["opened"]))


def test_tables_trace_to_checkpoints_pools_and_the_leakage_audit(smoke: Workflow) -> None:
    proc = smoke.arcbench("prov", "results/tables/official_audits.csv", "--json")
    assert proc.returncode == 0, proc.stderr
    seen: dict[str, str] = {}

    def walk(node: dict) -> None:
        seen[node["path"]] = node["sha256"]
        for kid in (node["job"] or {}).get("inputs", []):
            walk(kid)

    walk(json.loads(proc.stdout))
    for path in (
        "results/audits/leakage/local/pusht.json",
        "results/models/pusht/dinov2/predictor.pth",
        "results/models/pusht/dinov2/encoder.pth",
        "results/candidates/pusht/test/candidates.parquet",
        "results/candidates/metaworld/test/costs.parquet",
    ):
        assert seen.get(path) == sha256_file(smoke.workdir / path), path


def test_a_scorer_that_reads_held_out_costs_stops_the_tables(
    smoke: Workflow, tmp_path: Path
) -> None:
    repo, work = tmp_path / "repo", tmp_path / "work"
    shutil.copytree(smoke.repo, repo)
    shutil.copytree(smoke.workdir, work, symlinks=True)
    script = repo / "workflow" / "scripts" / "score.py"
    text = script.read_text()
    leak = (
        "    import pyarrow.parquet as pq\n"
        "    pq.read_table(snakemake.input.candidates.replace('candidates.parquet', 'costs.parquet'))\n"
    )
    start = "with job(snakemake) as j:\n"  # the job body's first line: the leak runs in the job
    assert start in text
    script.write_text(text.replace(start, start + leak))
    table = work / "results" / "tables" / "maze_mirage.csv"
    table.unlink()
    wf = Workflow(repo=repo, workdir=work, overlay=smoke.overlay)
    # --keep-going: both maze envs leak; without it the first failing audit stops the other
    proc = wf.snakemake("--keep-going", "results/tables/maze_mirage.csv", check=False)
    assert proc.returncode != 0
    log = (work / "logs" / "leakage_audit" / "local" / "wall.log").read_text()
    assert (
        "leak (dynamic): job score[env=wall,model=local,split=test] read "
        "results/candidates/wall/test/costs.parquet, the costs of wall/test"
    ) in log
    assert not table.exists() and not (work / "results/audits/leakage/local/wall.json").exists()
