"""The store's locking under SLURM: many cluster jobs putting objects into one store at once
(the same bytes from every job, and bytes of their own), while one of them verifies the store
under the exclusive lock between its puts."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from conftest import SlurmCluster

from arcbench.infra.store import Store

TASKS, OBJECTS = 8, 60
PUT = """
import json, os, sys, time
from arcbench.infra.store import Store

store, out = Store(sys.argv[1]), sys.argv[2]
task = int(os.environ["SLURM_ARRAY_TASK_ID"])
shas, start = [], time.time()
for i in range(OBJECTS):
    shas.append(store.put_bytes(f"shared object {i} ".encode() * 5000))
    shas.append(store.put_bytes(f"task {task} object {i} ".encode() * 5000))
    if task == 0 and i % 10 == 0:
        assert store.verify().corrupt == []
facts = {"job": os.environ["SLURM_JOB_ID"], "array": os.environ["SLURM_ARRAY_JOB_ID"],
         "shas": shas, "putting": [start, time.time()]}
with open(f"{out}/{task}.json", "w") as handle:
    json.dump(facts, handle)
"""


def test_cluster_jobs_put_into_one_store_at_once(
    slurm_cluster: SlurmCluster, tmp_path: Path
) -> None:
    script, out = tmp_path / "put.py", tmp_path / "out"
    script.write_text(f"OBJECTS = {OBJECTS}\n{PUT}")
    out.mkdir()
    store = tmp_path / "store"
    proc = subprocess.run(
        ["sbatch", "--parsable", "--wait", f"--array=0-{TASKS - 1}", "--chdir", str(tmp_path),
         "--output", str(out / "%a.log"),
         "--wrap", f"{sys.executable} {script} {store} {out}"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr + "".join(p.read_text() for p in out.glob("*.log"))
    results = [json.loads((out / f"{t}.json").read_text()) for t in range(TASKS)]
    array = proc.stdout.strip().split(";")[0]
    assert {r["array"] for r in results} == {array} and len({r["job"] for r in results}) == TASKS
    ran = {j: f for j, f in slurm_cluster.finished().items() if j in {r["job"] for r in results}}
    assert {f["JobState"] for f in ran.values()} == {"COMPLETED"} and len(ran) == TASKS
    spans = [r["putting"] for r in results]
    at_once = max(sum(s <= t < e for s, e in spans) for t, _ in spans)
    assert at_once >= 2, spans  # the puts really overlapped
    report = Store(store).verify()
    assert report.corrupt == [] and report.checked == OBJECTS * (TASKS + 1)
    assert all(Store(store).has(sha) for r in results for sha in r["shas"])
    assert list((store / "tmp").iterdir()) == []  # no write left half-done
