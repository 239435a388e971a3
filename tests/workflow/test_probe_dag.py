"""The probe, topology-stress and budget stages in the smoke DAG: outputs traced by `arcbench
prov`, the probe jobs covered by the leakage audit, selection blind to test costs, and the
locked-split guard against a second selection."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
from conftest import Workflow

from arcbench.infra.store import sha256_file


def _copy(smoke: Workflow, tmp_path: Path) -> Workflow:
    """A copy of the smoke build's working directory (and store), on the same checkout."""
    work = tmp_path / "work"
    shutil.copytree(smoke.workdir, work, symlinks=True)
    return Workflow(repo=smoke.repo, workdir=work, overlay=smoke.overlay)


def test_tables_are_traced_and_probe_jobs_audited(smoke: Workflow) -> None:
    for table in ("repair.csv", "topology_stress.csv", "cem_budget.csv"):
        proc = smoke.arcbench("prov", f"results/tables/{table}")
        assert proc.returncode == 0 and "<- rule" in proc.stdout, proc.stderr
    report = json.loads((smoke.workdir / "results/audits/leakage.json").read_text())
    jobs = {j["job"].split("[")[0] for j in report["jobs"]}
    assert {"probe_features", "probe_select", "probe_evaluate"} <= jobs
    for job in report["jobs"]:
        if job["job"].startswith("probe_select"):
            splits = {e["split"] for e in job["opened"] if e["role"] == "costs"}
            assert splits == {"train", "val"}, job  # what it read, seen at the OS level
    assert any("diagnostic" in t for t in report["diagnostic_tables"])
    selection = json.loads((smoke.workdir / "results/audits/selection.json").read_text())
    assert {s["env"] for s in selection} == {"pointmaze", "wall"}
    assert all(s["selected_on"] == "val" and s["retained"] == s["selected"] for s in selection)
    reruns = json.loads((smoke.workdir / "results/audits/reruns.json").read_text())
    assert reruns["max_abs_diff_same_seed"] == reruns["max_abs_score_diff_same_seed"] == 0.0


def test_selection_does_not_change_when_test_costs_do(smoke: Workflow, tmp_path: Path) -> None:
    wf = _copy(smoke, tmp_path)
    costs = wf.workdir / "results/candidates/wall/test/costs.parquet"
    table = pq.read_table(costs)
    flipped = pa.compute.multiply(table.column("true_cost"), -1.0)
    pq.write_table(
        table.set_column(table.schema.get_field_index("true_cost"), "true_cost", flipped), costs
    )
    selection = wf.workdir / "results/probe/wall/selection.json"
    before = sha256_file(selection)
    # the target before --forcerun, which takes every argument after it as a rule or file to force
    wf.snakemake(str(selection.relative_to(wf.workdir)), "--forcerun", "probe_select")
    assert sha256_file(selection) == before


def test_a_second_selection_against_the_locked_split_fails(smoke: Workflow, tmp_path: Path) -> None:
    wf = _copy(smoke, tmp_path)
    target = "results/scores/wall/test/probe/probe.parquet"
    wf.snakemake(target, "--forcerun", "probe_evaluate")  # the same selection again: passes
    # every probe spec changes (overlays merge into config.yaml), so any selection differs
    grid = {"extra_trees": {"n_estimators": [7], "min_samples_leaf": [1]}, "knn": {"k": [2]}}
    overlay = {**wf.overlay, "probe": {"grid": grid}}
    other = Workflow(repo=wf.repo, workdir=wf.workdir, overlay=overlay)
    proc = other.snakemake(target, check=False)
    assert proc.returncode != 0
    log = (wf.workdir / "logs/probe_evaluate/wall.log").read_text()
    assert "was already evaluated under selection" in log
