from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from conftest import run_record

from arcbench.cli import main
from arcbench.infra.config import per_env
from arcbench.infra.records import Records
from arcbench.infra.store import Store
from arcbench.scale_estimate import estimate
from arcbench.timings import measured_jobs

REPO = Path(__file__).resolve().parents[1]
SCALES = yaml.safe_load((REPO / "config.yaml").read_text())["scales"]


@pytest.fixture
def run(tmp_path: Path) -> tuple[Records, Path]:
    records = Records(Store(tmp_path / "store"))
    records.save(run_record("score", {"env": "pusht", "split": "test", "model": "local"}, 10))
    records.save(run_record("official_audits", {}, 2))
    for epochs, seconds in ((1, 4), (2, 8)):
        wildcards = {"env": "pusht", "variant": "local", "epochs": str(epochs)}
        records.save(run_record("train_predictor_epochs", wildcards, seconds))
    bench = tmp_path / "benchmarks" / "score" / "pusht" / "test" / "local.tsv"
    bench.parent.mkdir(parents=True)
    bench.write_text("s\tmax_rss\n10.0\t512.5\n")
    return records, tmp_path


def test_each_job_scales_by_its_own_counts(run: tuple[Records, Path]) -> None:
    records, workdir = run
    rows = {r.rule: r for r in estimate(measured_jobs(records, workdir), *_scales())}
    pools = [SCALES[s]["pools"]["pusht"]["test"] for s in ("default", "paper")]
    pool_ratio = (pools[1]["anchors"] * len(pools[1]["seeds"])) / (
        pools[0]["anchors"] * len(pools[0]["seeds"])
    )
    assert rows["score"].estimated_s == pytest.approx(10 * pool_ratio)
    assert rows["score"].max_rss_mb == 512.5
    assert rows["official_audits"].estimated_s == 2 and rows["official_audits"].max_rss_mb is None
    # 4 s an epoch at default's dataset, over the paper's epoch list at its dataset size
    data = [SCALES[s]["datasets"]["pusht"] for s in ("default", "paper")]
    data_ratio = (data[1]["trajectories"] * data[1]["length"]) / (
        data[0]["trajectories"] * data[0]["length"]
    )
    training = SCALES["paper"]["training"]
    shipped = per_env(training["predictor_epochs"], "pusht")  # trained as the main predictor
    epochs = sum(e for e in per_env(training["undertraining_epochs"], "pusht") if e != shipped)
    sweep = rows["train_predictor_epochs"]
    assert sweep.jobs == 2 and sweep.estimated_s == pytest.approx(4 * epochs * data_ratio)


def test_a_studys_seed_jobs_scale_to_the_target_studys_episode_runs(tmp_path: Path) -> None:
    """Per-seed jobs (the first seed sweeps every k, the others confirm): their time per
    episode-run, times the paper study's runs, whatever seeds the paper has."""
    records = Records(Store(tmp_path / "store"))
    default, paper = _scales()
    cl = default["closed_loop"]
    for i, seed in enumerate(cl["seeds"]):
        runs = cl["episodes"]["wall"] * len(cl["sweep_ks"] if i == 0 else cl["confirm_ks"])
        wildcards = {"env": "wall", "model": "local", "seed": str(seed)}
        records.save(run_record("masking_episodes", wildcards, 2 * runs))  # 2 s a run
    (row,) = estimate(measured_jobs(records, tmp_path), default, paper)
    target = paper["closed_loop"]
    runs = target["episodes"]["wall"] * (
        len(target["sweep_ks"]) + (len(target["seeds"]) - 1) * len(target["confirm_ks"])
    )
    assert row.jobs == len(cl["seeds"]) and row.estimated_s == pytest.approx(2 * runs)


def test_cli_prints_every_rule_and_rejects_an_unknown_scale(
    run: tuple[Records, Path], monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture
) -> None:
    records, workdir = run
    monkeypatch.chdir(workdir)
    config = str(REPO / "config.yaml")
    assert main(["--store", str(records.store.root), "estimate", "--config", config]) == 0
    out = capsys.readouterr().out
    assert all(rule in out for rule in ("score", "official_audits", "train_predictor_epochs"))
    argv = ["--store", str(records.store.root), "estimate", "--config", config, "--scale", "huge"]
    assert main(argv) == 2
    assert "expected a scale named 'huge'" in capsys.readouterr().err


def _scales() -> tuple[dict, dict]:
    return SCALES["default"], SCALES["paper"]
