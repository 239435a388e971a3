"""The DAG end to end at smoke scale: provenance, partial rebuilds, config errors, fetch errors.

Uses the session's shared smoke build (conftest.smoke); tests that need a failing run use a
working directory of their own.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import (
    REPO,
    Workflow,
    copy_repo,
    make_checkpoint_source,
    reruns_after_edit,
    scheduled_jobs,
)

from arcbench.infra.config import load_yaml
from arcbench.infra.store import sha256_file
from arcbench.layout import table_of
from arcbench.report.figures import FIGURES

CHECKPOINT = "resources/checkpoints/local_test.pth"


def _walk(node: dict):
    yield node
    job = node.get("job") or {}
    for kid in job.get("inputs", []):
        yield from _walk(kid)


def test_prov_json_lists_inputs_with_hashes_matching_the_files(smoke: Workflow) -> None:
    proc = smoke.arcbench("prov", CHECKPOINT, "--json")
    assert proc.returncode == 0, proc.stderr
    tree = json.loads(proc.stdout)
    assert tree["job"]["rule"] == "fetch_checkpoint"
    source = tree["job"]["sources"][0]
    assert source["url"].startswith("file://") and source["pinned"]
    for node in _walk(tree):
        assert node["sha256"] == sha256_file(smoke.workdir / node["path"]), node["path"]
    assert sha256_file(smoke.workdir / CHECKPOINT) == source["sha256"]


def test_the_best_candidate_id_is_spread_over_the_pool(smoke: Workflow) -> None:
    """No id carries the answer: across each env's test pool the best candidate sits at many
    different ids (it sat at cand_id 0 on every Push-T and MetaWorld anchor before ids were
    shuffled)."""
    import pandas as pd

    for env in ("pusht", "metaworld", "umaze", "fourrooms"):
        costs = pd.read_parquet(smoke.workdir / f"results/candidates/{env}/test/costs.parquet")
        best = costs.loc[costs.groupby("anchor_id")["true_cost"].idxmin(), "cand_id"]
        assert best.nunique() > 1 and (best == 0).mean() < 0.5, (env, best.tolist())


def test_prov_text_and_dot(smoke: Workflow) -> None:
    text = smoke.arcbench("prov", CHECKPOINT)
    assert text.returncode == 0 and "rule fetch_checkpoint [name=local_test]" in text.stdout
    dot = smoke.arcbench("prov", CHECKPOINT, "--dot")
    assert dot.returncode == 0 and dot.stdout.startswith("digraph lineage")


def test_prov_of_a_non_artifact_exits_2(smoke: Workflow) -> None:
    proc = smoke.arcbench("prov", "overlay.yaml")
    assert proc.returncode == 2 and "not a workflow artifact" in proc.stderr


def test_every_figure_is_built_from_its_table(smoke: Workflow) -> None:
    built = {p.stem for p in (smoke.workdir / "results" / "figures").glob("*.png")}
    # the workflow's list is the module's, plus the two filmstrips drawn from replays
    assert built == {*FIGURES, "vjepa_mirage_examples", "masking_example"}
    for name in FIGURES:
        proc = smoke.arcbench("prov", f"results/figures/{name}.pdf", "--json")
        assert proc.returncode == 0, proc.stderr
        job = json.loads(proc.stdout)["job"]
        assert job["rule"] == "figure"
        assert [i["path"] for i in job["inputs"]] == [f"results/tables/{table_of(name)}.csv"]


def test_store_of_the_smoke_build_verifies(smoke: Workflow) -> None:
    proc = smoke.arcbench("store", "verify")
    assert proc.returncode == 0, proc.stderr
    assert (
        smoke.arcbench("store", "gc")
        .stdout.strip()
        .endswith("would remove 0 object(s) (dry run; pass --yes to delete)")
    )


def test_verify_remembers_what_it_quarantined(tmp_path: Path) -> None:
    """A corrupt object of a live result is quarantined and restored from the intact results
    file; when the results file is bad too, verify says MISSING (exit 1), moves the file aside,
    and the next run rebuilds it with the same bytes."""
    wf = Workflow(repo=REPO, workdir=tmp_path / "work", overlay={"scale": "smoke"})
    wf.workdir.mkdir()
    target = "results/candidates/wall/test/anchors.parquet"
    wf.snakemake(target)
    result = wf.workdir / target
    original = sha256_file(result)
    obj = wf.store / "objects" / "sha256" / original[:2] / original

    def corrupt(path: Path) -> None:
        path.chmod(0o644)
        path.write_bytes(b"bit rot")

    corrupt(obj)
    first = wf.arcbench("store", "verify")
    assert first.returncode == 1 and f"CORRUPT {original}" in first.stderr
    assert f"RESTORED {target}" in first.stdout
    again = wf.arcbench("store", "verify")
    assert again.returncode == 0 and "0 corrupt, 0 restored, 0 missing" in again.stdout

    corrupt(obj)
    corrupt(result)
    bad = wf.arcbench("store", "verify")
    assert bad.returncode == 1 and f"MISSING {target}" in bad.stderr and not result.exists()
    assert wf.arcbench("store", "verify").returncode == 1  # still missing: not forgotten
    assert scheduled_jobs(wf.snakemake("-n", target).stdout) == {"candidate_pool": 1}
    wf.snakemake(target)
    assert sha256_file(result) == original
    assert wf.arcbench("store", "verify").returncode == 0


def test_partial_rebuilds_are_precise(smoke: Workflow) -> None:
    """Nothing reruns when nothing changed; an edit reruns exactly the jobs whose code it is."""
    assert scheduled_jobs(smoke.snakemake("-n", *SMOKE_TARGETS).stdout) == {}
    config = load_yaml(smoke.repo / "config.yaml")
    pools = config["scales"]["smoke"]["pools"]
    n_pools = {env: len(splits) for env, splits in pools.items()}
    total = sum(n_pools.values())
    scored = config["scoring"]["envs"]  # one main local model and score job per env (test split)
    training = config["scales"]["smoke"]["training"]
    variants = 2 * (2 + len(training["undertraining_epochs"]))  # Push-T, MetaWorld: swaps + sweep
    encoders = len(scored) + 2 * 2
    models = {
        "train_encoder": encoders,
        "train_predictor": encoders,
        "train_predictor_epochs": 2 * len(training["undertraining_epochs"]),
        "heldout_losses": 2,  # the undertraining budgets' held-out losses, Push-T and MetaWorld
    }
    probe_envs = len(config["probe"]["envs"])
    topology = 4  # U-Maze, FourRooms, each under both anchor protocols: one diagnostic job each
    score_jobs = len(scored) + variants
    closed_envs = len(config["closed_loop"]["envs"])  # one study (a job per seed), audit per env
    seeds = len(config["scales"]["smoke"]["closed_loop"]["seeds"])
    cadence_seeds = len(config["scales"]["smoke"]["cadence"]["seeds"])
    cadence_envs = 2  # Push-T, MetaWorld: one episodes job per backbone, one audit per env
    gap_envs = len(config["gap"]["envs"])  # one probe-data job, audit per env; one per planner
    # the closed-loop studies run each local family: the stand-in, the end-to-end JEPA (trained
    # and scored on every scored env: its score audits, its Table 2 columns) and its proprio-only
    # control; the end-to-end JEPA also plans each further objective of the list; the floors
    # run on the masking and the development episodes; the gap study plans no control
    families = len(config["closed_loop"]["local_families"])
    further = len(config["closed_loop"]["objective"]) - 1
    gap_families = families - 1
    lewm_scores = len(scored)
    floors = {"floor_episodes": 2 * closed_envs * len(config["closed_loop"]["floors"])}
    audits = (
        score_jobs + lewm_scores + probe_envs + topology + closed_envs + cadence_envs + gap_envs
    )
    development = {
        "lewm_development": 2 * closed_envs,  # lewm's and its control's
        "lewm_development_objective": further * closed_envs,
        "lewm_development_table": 1,
    }
    attribution = {"channel_attribution": 1}

    def one(*names: str) -> dict[str, int]:
        return {name: 1 for name in names}

    # the first-plan probe, and what reads its leakage audit
    first_plan = {
        "mirage_probe": closed_envs * families,
        "mirage_probe_objective": closed_envs * further,
        **one("mirage_enrichment", "masking", "replan_k", "paper_comparison"),
        **attribution,
    }
    diagnosed = len(config["closed_loop"]["diagnosis_envs"])
    diagnosis = {  # the planning diagnosis re-plans episodes through the same code
        "planning_diagnosis": diagnosed * families,
        "planning_diagnosis_objective": diagnosed * further,
        "planning_diagnosis_table": 1,
    }
    closed_loop = {
        "masking_episodes": closed_envs * seeds * families,
        "masking_merge": closed_envs * families,
        "masking_episodes_objective": closed_envs * seeds * further,
        "masking_merge_objective": closed_envs * further,
        **diagnosis,
        **first_plan,
        **one("masking", "replan_k", "leakage_audit_all", "figure_masking_example"),
        "paper_comparison": 1,  # it reads Table 6 and the enrichment
    }

    cadence = {
        # the three local backbones of the encoder swap, a job per seed
        "cadence_episodes": cadence_envs * 3 * cadence_seeds,
        "cadence_merge": cadence_envs * 3,
        **one("vjepa_masking", "leakage_audit_all", "paper_comparison"),
    }

    gap_planners = {  # the closed-loop gap's planners and what reads them
        "gap_episodes": gap_envs * len(config["gap"]["planners"]) * gap_families,
        "leakage_audit": gap_envs,
        **one("closed_loop_gap", "leakage_audit_all", "paper_comparison"),
    }
    gap = {"gap_probe": gap_envs, **gap_planners}  # and the probe's data, executed prefixes

    def plus(*parts: dict[str, int]) -> dict[str, int]:
        """Jobs of several chains together: leakage audits add up, every other job runs once."""
        merged: dict[str, int] = {}
        for part in parts:
            for name, n in part.items():
                add = name == "leakage_audit" and name in merged
                merged[name] = merged[name] + n if add else max(merged.get(name, 0), n)
        return merged

    model_tables = one(
        "undertraining_table",
        "official_audits",
        "cost_definition_sensitivity",
        "lewm_audits",
        "maze_mirage",
        "vjepa_encoder_swap",
        "family_decomposition",
        "paper_comparison",
    )
    probe_chain = {
        "probe_select": probe_envs,
        "probe_evaluate": probe_envs,
        "leakage_audit": probe_envs,
        "leakage_audit_all": 1,
        **one("probe_reruns", "cem_budget", "repair_table", "selection_audit", "paper_comparison"),
    }
    after_scores = {
        **model_tables,
        **probe_chain,
        "reproducibility": 1,
        "probe_features": 3 * probe_envs,
        "score": score_jobs + lewm_scores,
    }
    leakage_chain = {  # every audit and every table that depends on one
        "leakage_audit": audits,
        "leakage_audit_all": 1,
        **{k: 1 for k in model_tables},
        **one("cem_budget", "repair_table", "selection_audit", "topology_stress"),
        **one("masking", "replan_k", "mirage_enrichment", "figure_examples", "vjepa_masking"),
        **attribution,
        "closed_loop_gap": 1,
    }
    closed_loop_tables = one(
        "masking",
        "replan_k",
        "mirage_enrichment",
        "paper_comparison",
        "planning_diagnosis_table",
        "lewm_development_table",
        "channel_attribution",
    )
    cases = {
        # module edited -> jobs expected to rerun (extend as stages land)
        "src/arcbench/infra/store.py": {},  # infrastructure: never reruns anything
        "src/arcbench/infra/tracing.py": {},  # infrastructure: how opens are recorded
        "src/arcbench/infra/job.py": {},  # infrastructure: the job contract
        "src/arcbench/layout.py": leakage_chain,  # the artifact roles the audit reads
        "src/arcbench/audit/metrics.py": plus(  # the first-plan probe ranks by it too
            {
                **model_tables,
                **probe_chain,
                **first_plan,
                "leakage_audit": probe_envs + closed_envs,
                **one("topology_stress", "figure_examples"),
            },
            gap,  # the action-only probe is one of the probe's families
        ),
        "src/arcbench/audit/summaries.py": one(
            "undertraining_table",
            "cost_definition_sensitivity",
            "lewm_audits",
            "family_decomposition",
            "maze_mirage",
            "official_audits",
            "repair_table",
            "topology_stress",
            "vjepa_encoder_swap",
            "paper_comparison",
        ),
        "src/arcbench/audit/decomposition.py": one(
            "vjepa_encoder_swap", "family_decomposition", "paper_comparison"
        ),
        "src/arcbench/audit/comparison.py": one("paper_comparison"),
        "src/arcbench/report/figures.py": {
            "figure": len(FIGURES),
            **one("figure_examples", "figure_masking_example"),
        },
        "src/arcbench/report/examples.py": one("figure_examples"),
        "src/arcbench/probe/models.py": plus(probe_chain, gap),
        "src/arcbench/audit/budget.py": one("cem_budget"),
        "src/arcbench/probe/repair.py": one(
            "probe_reruns", "repair_table", "selection_audit", "paper_comparison"
        ),
        "src/arcbench/audit/leakage.py": leakage_chain,
        "src/arcbench/models/objectives.py": {
            **after_scores,
            **closed_loop,
            **cadence,
            **gap,  # the probe's data job reuses the planner's action conversion
            **development,
            **floors,  # they execute actions through the planner's conversion
            "diagnostic_score": topology,  # the scorer registry holds the diagnostics too
            **one("topology_stress", "figure_examples"),
            "leakage_audit": audits,
        },
        "src/arcbench/pools/execution.py": {
            "candidate_costs": total,
            "official_costs": len(scored),  # the official cost of every scored test pool
            "diagnostic_score": topology,
            **model_tables,
            **probe_chain,
            **first_plan,  # it executes its candidates through the same code
            **gap,  # the gap's probe data read the re-executed train costs
            **one("topology_stress", "figure_examples"),
            "leakage_audit": probe_envs + topology + closed_envs + gap_envs,
        },
        "src/arcbench/envs/grids.py": {  # U-Maze, FourRooms
            "candidate_pool": topology,
            "candidate_costs": topology,
            "diagnostic_score": topology,
            "leakage_audit": topology,
            **one("leakage_audit_all", "topology_stress", "paper_comparison"),
        },
        "src/arcbench/models/train.py": {
            **models,
            "train_lewm": lewm_scores,  # it shares the stand-ins' seeded initialisation
            "train_proprio_only": closed_envs,  # and so does its control
            **after_scores,
            **closed_loop,
            **cadence,
            **gap_planners,
            **development,
            "leakage_audit": audits - topology,  # every audit but the topology diagnostics
            "figure_examples": 1,
        },
        "src/arcbench/envs/wall.py": {
            "candidate_pool": n_pools["wall"],
            "candidate_costs": n_pools["wall"],
            **one("official_costs", "cost_definition_sensitivity", "data_stats_comparison"),
            "probe_features": n_pools["wall"],
            "leakage_audit": 4,  # local/wall, lewm/wall, probe/wall, masking/wall
            **one("dataset", "train_encoder", "train_predictor", "reproducibility"),
            **one("lewm_dataset", "train_lewm", "lewm_development_table", "train_proprio_only"),
            "lewm_development": 2,  # lewm's and its control's
            "lewm_development_objective": further,
            "floor_episodes": 2 * len(config["closed_loop"]["floors"]),  # masking, development
            "score": 2,  # the stand-in's and lewm's
            "masking_episodes": seeds * families,
            "masking_merge": families,
            "mirage_probe": families,
            "masking_episodes_objective": seeds * further,
            "masking_merge_objective": further,
            "mirage_probe_objective": further,
            **one("masking", "replan_k", "mirage_enrichment", "lewm_audits", "channel_attribution"),
            **one("probe_select", "probe_evaluate", "leakage_audit_all", "maze_mirage"),
            **one("probe_reruns", "cem_budget", "repair_table", "selection_audit"),
            **one("paper_comparison"),
        },
        "src/arcbench/formats/arrays.py": {  # the datasets', probe features' and episodes' npz
            "dataset": 4,
            "dev_dataset": 2,
            "data_stats_comparison": 1,
            "lewm_dataset": 4,
            **models,
            "train_lewm": lewm_scores,
            "train_proprio_only": closed_envs,
            **after_scores,
            **closed_loop,
            **cadence,
            **gap,
            **development,
            **floors,
            "leakage_audit": audits - topology,  # every audit but the topology diagnostics
            "figure_examples": 1,
        },
        "src/arcbench/runtime.py": {  # not the download: runtime reaches it only via the job
            "dataset": 4,
            "dev_dataset": 2,
            "data_stats_comparison": 1,
            "lewm_dataset": 4,
            "train_lewm": lewm_scores,
            "train_proprio_only": closed_envs,
            **development,
            **floors,
            "candidate_pool": total,
            "candidate_costs": total,
            "official_costs": len(scored),
            "diagnostic_score": topology,
            **one("topology_stress", "figure_examples"),
            **models,
            **after_scores,
            **closed_loop,
            **cadence,
            **gap,
            "leakage_audit": audits,
        },
        "src/arcbench/planning/cem.py": {
            **closed_loop,
            **cadence,
            **gap,
            **development,
            **floors,
            "leakage_audit": closed_envs + cadence_envs + gap_envs,
        },
        "src/arcbench/planning/gap.py": gap_planners,
        "src/arcbench/audit/closed_loop_gap.py": one("closed_loop_gap", "paper_comparison"),
        "src/arcbench/audit/cadence.py": one("vjepa_masking", "paper_comparison"),
        "src/arcbench/planning/mirage.py": {
            **first_plan,
            "leakage_audit": closed_envs,
            "leakage_audit_all": 1,
        },
        "src/arcbench/audit/masking.py": closed_loop_tables,
        # the closed-loop tables' row builders (arcbench.report.masking_rows) import both
        "src/arcbench/audit/attribution.py": closed_loop_tables,
    }
    for module, expected in cases.items():
        redrawn = sum(table_of(name) in expected for name in FIGURES)  # reruns with its table
        expected = {**expected, "figure": redrawn} if redrawn else expected
        if "paper_comparison" in expected:  # results/summary.md is written from it
            expected = {**expected, "summary": 1}
        assert reruns_after_edit(smoke, module) == expected, module
    assert scheduled_jobs(smoke.snakemake("-n", *SMOKE_TARGETS).stdout) == {}


SMOKE_TARGETS = ("all", CHECKPOINT)


def test_bad_config_stops_before_any_job(tmp_path: Path) -> None:
    wf = Workflow(repo=REPO, workdir=tmp_path, overlay={"seed": "zero", "treads": 2})
    proc = wf.snakemake("-n", check=False)
    assert proc.returncode != 0
    output = proc.stdout + proc.stderr
    assert "key 'seed': expected type integer, got 'zero'" in output
    assert "unknown key(s) ['treads']" in output


def test_config_is_validated_before_any_key_is_read(tmp_path: Path) -> None:
    """A missing `scale` or a `locks: 7` is a named config error, not a KeyError from the rules;
    nested `--config` values (strings to Snakemake) are parsed where numbers are expected."""
    repo = copy_repo(tmp_path / "repo")
    config = (repo / "config.yaml").read_text()
    (repo / "config.yaml").write_text(config.replace("scale: default\n", "", 1))
    wf = Workflow(repo=repo, workdir=tmp_path / "work")
    wf.workdir.mkdir()
    proc = wf.snakemake("-n", "--config", "locks=7", check=False)
    output = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "KeyError" not in output and "TypeError" not in output
    assert "missing required key(s) ['scale']" in output
    assert "key 'locks': expected type string, got 7" in output
    ok = Workflow(repo=REPO, workdir=tmp_path / "ok", overlay={"scale": "smoke"})
    ok.workdir.mkdir()
    ok.snakemake("-n", "--config", "fetch={'retries':1,'backoff_s':0.5,'timeout_s':60}")


def test_checkpoint_with_wrong_hash_leaves_nothing(tmp_path: Path) -> None:
    source, sha = make_checkpoint_source(tmp_path / "upstream")
    wrong = "1" * 64
    wf = Workflow(
        repo=REPO,
        workdir=tmp_path / "work",
        overlay={"checkpoints": {"local_test": {"url": source.as_uri(), "sha256": wrong}}},
    )
    wf.workdir.mkdir()
    proc = wf.snakemake(CHECKPOINT, check=False)
    assert proc.returncode != 0
    log = (wf.workdir / "logs/fetch_checkpoint/local_test.log").read_text()
    assert f"expected {wrong}, got {sha}" in log
    assert not (wf.workdir / CHECKPOINT).exists()
    assert not list((wf.store / "objects").rglob("*")) if (wf.store / "objects").exists() else True


def test_unpinned_checkpoint_is_refused_by_default(tmp_path: Path) -> None:
    source, _ = make_checkpoint_source(tmp_path / "upstream")
    wf = Workflow(
        repo=REPO,
        workdir=tmp_path / "work",
        overlay={"checkpoints": {"local_test": {"url": source.as_uri(), "sha256": None}}},
    )
    wf.workdir.mkdir()
    assert wf.snakemake(CHECKPOINT, check=False).returncode != 0
    assert (
        "has no pinned sha256" in (wf.workdir / "logs/fetch_checkpoint/local_test.log").read_text()
    )
    assert not (wf.workdir / "resources").exists() or not any(
        (wf.workdir / "resources").rglob("*.pth")
    )


@pytest.mark.parametrize("tool", ["lint", "snakefmt"])
def test_workflow_is_lint_and_format_clean(tool: str) -> None:
    import subprocess
    import sys

    bin_dir = Path(sys.executable).parent
    if tool == "lint":
        cmd = [
            str(bin_dir / "snakemake"),
            "--lint",
            "-s",
            str(REPO / "Snakefile"),
            "--directory",
            str(REPO),
        ]
    else:
        cmd = [
            str(bin_dir / "snakefmt"),
            "--check",
            str(REPO / "Snakefile"),
            str(REPO / "workflow" / "rules"),
        ]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_changed_test_split_fails_against_its_lock(tmp_path: Path) -> None:
    """A pool that no longer matches its committed lock stops the build, naming both hashes."""
    import json

    repo = copy_repo(tmp_path / "repo")
    lock_path = repo / "locks" / "smoke" / "wall.json"
    lock = json.loads(lock_path.read_text())
    lock["anchors_sha256"] = "0" * 64
    lock_path.write_text(json.dumps(lock))
    wf = Workflow(repo=repo, workdir=tmp_path / "work", overlay={"scale": "smoke"})
    wf.workdir.mkdir()
    proc = wf.snakemake("results/candidates/wall/test/anchors.parquet", check=False)
    assert proc.returncode != 0
    log = (wf.workdir / "logs/candidate_pool/wall/test.log").read_text()
    assert "the locked 'test' split of wall (scale smoke) would change" in log
    assert "0" * 64 in log
    assert not (wf.workdir / "results/candidates/wall/test/anchors.parquet").exists()


def test_rebuild_on_one_core_gives_byte_identical_artifacts(
    smoke: Workflow, tmp_path: Path
) -> None:
    """Same config and seed in a fresh working directory, under `--cores 1` where the smoke build
    had 2, and without the job server, which ran the smoke build's untraced jobs: every file the
    rebuild writes under results/ has the smoke build's bytes - pools and costs (here executed
    by 2 workers where the smoke build had the config's 1, on Snakemake's 1 core: the worker
    count never changes a cost), datasets, models (trained in fresh interpreters here, forked
    from the warm server there), scores and the leakage audit (no run-record hashes or times in
    it). Run records may differ."""
    targets = [
        "results/candidates/wall/test/costs.parquet",
        "results/candidates/pusht/test/costs.parquet",
        "results/candidates/metaworld/test/costs.parquet",
        "results/datasets/pointmaze/data.npz",
        "results/audits/leakage/local/wall.json",
    ]
    # `threads` is merged into config.yaml's
    overlay = {**smoke.overlay, "threads": {"costs": 2}, "job_server": False}
    wf = Workflow(repo=smoke.repo, workdir=tmp_path / "again", overlay=overlay)
    wf.workdir.mkdir()
    wf.snakemake(*targets, "--cores", "1")
    produced = sorted(
        p.relative_to(wf.workdir).as_posix()
        for p in (wf.workdir / "results").rglob("*")
        if p.is_file()
    )
    assert {*targets, "results/models/wall/dinov2/predictor.pth"} <= set(produced)
    assert "results/scores/wall/test/local/official_l2.parquet" in produced
    differ = [f for f in produced if sha256_file(wf.workdir / f) != sha256_file(smoke.workdir / f)]
    assert differ == []
    log = (wf.workdir / "logs/candidate_costs/wall/test.log").read_text()
    assert "2 threads (config) on 1 core(s)" in log
    assert not (wf.workdir / "logs" / "job_server.log").exists()
