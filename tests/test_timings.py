"""Per-rule timings from a run's records and benchmark files (`arcbench timings`)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import run_record

from arcbench.cli import main
from arcbench.infra.records import Records
from arcbench.infra.store import Store
from arcbench.timings import measured_jobs, rule_timings


def _bench(workdir: Path, relative: str, cpu: str, rss: str) -> None:
    tsv = workdir / "benchmarks" / relative
    tsv.parent.mkdir(parents=True, exist_ok=True)
    tsv.write_text(f"s\tmax_rss\tcpu_time\n1.0\t{rss}\t{cpu}\n")


@pytest.fixture
def run(tmp_path: Path) -> tuple[Store, Path]:
    store = Store(tmp_path / "store")
    records = Records(store)
    for seed, seconds in (("100", 30), ("101", 50)):
        wildcards = {"env": "wall", "model": "lewm", "seed": seed}
        records.save(run_record("masking_episodes", wildcards, seconds))
    records.save(run_record("score", {"env": "wall", "split": "test", "model": "local"}, 70))
    records.save(run_record("official_audits", {}, 2))
    _bench(tmp_path, "masking_episodes/wall/lewm/seed100.tsv", "25.5", "300")
    _bench(tmp_path, "masking_episodes/wall/lewm/seed101.tsv", "40.0", "420.5")
    _bench(tmp_path, "score/wall/test/local.tsv", "60.0", "700")
    _bench(tmp_path, "score/wall/test/lewm.tsv", "1.0", "9999")  # another job's file
    return store, tmp_path


def test_each_rule_sums_its_jobs_from_records_and_benchmarks(run: tuple[Store, Path]) -> None:
    store, workdir = run
    rows = {r.rule: r for r in rule_timings(measured_jobs(Records(store), workdir))}
    episodes = rows["masking_episodes"]
    assert (episodes.jobs, episodes.wall_s, episodes.longest_s) == (2, 80.0, 50.0)
    assert episodes.cpu_s == 65.5 and episodes.max_rss_mb == 420.5  # seed<N> parts matched
    assert rows["score"].cpu_s == 60.0 and rows["score"].max_rss_mb == 700.0
    # a rule without benchmark files has wall time only
    assert rows["official_audits"].cpu_s is None and rows["official_audits"].max_rss_mb is None
    assert list(rows) == ["masking_episodes", "score", "official_audits"]  # most wall first


def test_cli_prints_a_table_or_json_and_refuses_an_empty_store(
    run: tuple[Store, Path], tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    store, workdir = run
    args = ["--store", str(store.root), "timings", "--workdir", str(workdir)]
    assert main(args) == 0
    table = capsys.readouterr().out.splitlines()
    assert table[0].split()[:3] == ["rule", "jobs", "wall"]
    assert table[-1].split()[:3] == ["all", "4", "152.0"]
    assert main([*args, "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert rows[0]["rule"] == "masking_episodes" and rows[0]["cpu_s"] == 65.5
    assert main(["--store", str(tmp_path / "empty"), "timings"]) == 2
    assert "no run records" in capsys.readouterr().err


def test_a_job_the_job_server_forked_is_measured_by_its_record(tmp_path: Path) -> None:
    """Its benchmark file measured only the process that handed the job over (its tree does
    not hold the server's forked child); the record's own measurements stand in."""
    records = Records(Store(tmp_path / "store"))
    served = run_record("dataset", {"env": "wall"}, 20)
    served["process"] = {"job_server": True, "cpu_s": 18.5, "max_rss_mb": 512.0}
    records.save(served)
    fresh = run_record("dataset", {"env": "pusht"}, 30)
    fresh["process"] = {"job_server": False, "cpu_s": 1.0, "max_rss_mb": 1.0}
    records.save(fresh)
    _bench(tmp_path, "dataset/wall.tsv", "0.2", "40")
    _bench(tmp_path, "dataset/pusht.tsv", "29.0", "600")
    jobs = {j.wildcards["env"]: j for j in measured_jobs(records, tmp_path)}
    assert (jobs["wall"].cpu_s, jobs["wall"].max_rss_mb) == (18.5, 512.0)
    assert (jobs["pusht"].cpu_s, jobs["pusht"].max_rss_mb) == (29.0, 600.0)
