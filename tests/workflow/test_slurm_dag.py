"""The workflow on a real SLURM cluster, through Snakemake's executor plugin and the shipped
profile: Push-T's chain from its candidate pool to the Table 2 audit runs as SLURM jobs, one of
them is cancelled by SLURM mid-run and submitted again, and what comes out is the local smoke
build's bytes and provenance. The models come from the smoke build (training is the local
DAG's to test); the cluster's per-job cost is seconds of submission and status polling."""

from __future__ import annotations

import re
import shutil
import subprocess
import threading
import time
from contextlib import chdir
from pathlib import Path

import pytest
from conftest import REPO, SlurmCluster, Workflow, scheduled_jobs

from arcbench.infra.records import Records
from arcbench.infra.store import Store, sha256_file

pytestmark = pytest.mark.smoke

TARGET = "results/tables/official_audits.csv"
CHAIN = (  # Push-T's part of Table 2, from the candidate pool on
    *(
        f"results/candidates/pusht/test/{name}.parquet"
        for name in ("anchors", "candidates", "costs")
    ),
    "results/scores/pusht/test/local",
    "results/audits/leakage/local/pusht.json",
    "results/tables/official_audits.csv",
    "results/tables/official_audits.tex",
)
# This one-node cluster keeps no accounting database (squeue, not sacct), and its jobs take
# seconds, so the first status check comes after one second instead of the plugin's 40.
CLUSTER_ARGS = (
    "--profile", str(REPO / "workflow/profiles/slurm"),
    "--slurm-status-command", "squeue",
    "--slurm-init-seconds-before-status-checks", "1",
)  # fmt: skip
# The record fields that say where a result came from (not when, nor on which machine).
PROVENANCE = ("rule", "wildcards", "params", "code", "inputs", "outputs", "sources", "git",
              "python", "packages", "environment_lock_sha256", "threads")  # fmt: skip
KILLED = "rule_score_wildcards_pusht_test_local"  # the SLURM comment of the job to cancel


def _cancel_once(comment: str, found: list[str], stop: threading.Event) -> None:
    """scancel the first job with this comment, a few seconds into its run (mid-job)."""
    while not stop.is_set():
        queue = subprocess.run(["squeue", "-h", "-o", "%i|%T|%k"], capture_output=True, text=True)
        for line in queue.stdout.splitlines():
            job_id, state, job_comment = line.split("|", 2)
            if job_comment == comment and state == "RUNNING":
                time.sleep(4)
                subprocess.run(["scancel", job_id], check=True)
                found.append(job_id)
                return
        time.sleep(0.3)


def _run_with_one_cancel(wf: Workflow) -> tuple[subprocess.CompletedProcess[str], list[str]]:
    killed: list[str] = []
    stop = threading.Event()
    watcher = threading.Thread(target=_cancel_once, args=(KILLED, killed, stop), daemon=True)
    watcher.start()
    try:
        proc = wf.snakemake(*CLUSTER_ARGS, TARGET, check=False)
    finally:
        stop.set()
        watcher.join()
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc, killed


def _submitted(log: str) -> dict[str, str]:
    """SLURM job id -> the rule[wildcards] it ran, from the plugin's submission lines."""
    found = re.findall(r"submitted with SLURM jobid (\d+) \(log: \S*/slurm_logs/rule_(\w+?)/", log)
    return dict(found)


def test_the_audit_chain_runs_on_slurm_with_the_local_builds_bytes_and_provenance(
    smoke: Workflow, slurm_cluster: SlurmCluster, tmp_path: Path
) -> None:
    work = tmp_path / "work"
    shutil.copytree(smoke.workdir, work, symlinks=True)
    wf = Workflow(repo=smoke.repo, workdir=work, overlay=smoke.overlay)
    rebuilt = sorted(  # what the chain wrote, removed so that SLURM writes it again
        str(p.relative_to(work))
        for part in CHAIN
        for p in ([work / part] if (work / part).is_file() else (work / part).rglob("*"))
    )
    for part in CHAIN:
        target = work / part
        shutil.rmtree(target) if target.is_dir() else target.unlink()
    planned = scheduled_jobs(wf.snakemake("-n", TARGET).stdout)
    assert planned == {"candidate_pool": 1, "candidate_costs": 1, "score": 1,
                       "leakage_audit": 1, "official_audits": 1}  # fmt: skip

    proc, killed = _run_with_one_cancel(wf)

    # every file under results/ has the local build's bytes: nothing lost, nothing corrupt
    files = sorted(p.relative_to(work) for p in (work / "results").rglob("*") if p.is_file())
    assert [f for f in files if sha256_file(work / f) != sha256_file(smoke.workdir / f)] == []
    assert Store(wf.store).verify().corrupt == []
    # each planned job ran as a SLURM job, and the cancelled one ran again
    log = proc.stdout + proc.stderr
    submitted, finished = _submitted(log), slurm_cluster.finished()
    assert sorted(submitted.values()) == sorted(
        ["candidate_pool", "candidate_costs", "score", "score", "leakage_audit", "official_audits"]
    )
    assert len(killed) == 1 and finished[killed[0]]["JobState"] == "CANCELLED"
    assert f"SLURM-job '{killed[0]}' failed, SLURM status is: 'CANCELLED'" in log
    # the records: written inside a completed SLURM job, same provenance as the local build,
    # and the same bytes, though the local build's jobs ran in its job servers
    smoke_records, records = Records(Store(smoke.store)), Records(Store(wf.store))
    assert len(rebuilt) == 10 and set(rebuilt) <= set(map(str, files))  # pool 3, scores 4, 3
    for path in rebuilt:
        with chdir(work):
            _, record = records.producer(path)
        with chdir(smoke.workdir):
            _, local = smoke_records.producer(path)
        job_id = record["host"]["slurm_job"]
        assert job_id in submitted and job_id != killed[0], path
        assert finished[job_id]["JobState"] == "COMPLETED" and local["host"]["slurm_job"] is None
        # a cluster job starts as before, not in a job server (the local build's were forked)
        assert not record["process"]["job_server"] and local["process"]["job_server"], path
        assert {k: record[k] for k in PROVENANCE} == {k: local[k] for k in PROVENANCE}, path
    with chdir(work):
        tree = wf.arcbench("prov", TARGET)
    assert tree.returncode == 0 and " on SLURM job " in tree.stdout, tree.stderr


def test_device_cuda_jobs_ask_slurm_for_a_gpu(
    smoke: Workflow, slurm_cluster: SlurmCluster, tmp_path: Path
) -> None:
    """With `device: cuda` the torch rules request `--gpus=1`; this cluster has no GPU, so
    sbatch refuses the first of them and nothing is written in its place."""
    work = tmp_path / "work"
    shutil.copytree(smoke.workdir, work, symlinks=True)
    wf = Workflow(repo=smoke.repo, workdir=work, overlay={**smoke.overlay, "device": "cuda"})
    target = "results/models/pusht/dinov2/encoder.pth"
    before = sha256_file(work / target)
    proc = wf.snakemake(*CLUSTER_ARGS, "--verbose", target, check=False)
    log = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert re.search(r"sbatch call: sbatch .*--comment rule_train_encoder_wildcards_pusht_dinov2"
                     r" .*--gpus=1", log), log  # fmt: skip
    assert "SLURM sbatch failed" in log
    # Snakemake cleared the old output for the rebuild; nothing took its place, and the old
    # bytes are still in the store
    assert not (work / target).exists() and Store(wf.store).has(before)
