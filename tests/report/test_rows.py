"""The table row builders, called outside Snakemake on the smoke build's files, give the very
bytes the DAG wrote; and their typeset cells say what the paper's tables print."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import Workflow

from arcbench import layout
from arcbench.formats import tables
from arcbench.infra.config import load_yaml
from arcbench.models.backbones import swap_backbones
from arcbench.probe.table import REPAIR, repair_rows
from arcbench.report import rows, stats_rows, swap_rows
from arcbench.report.writers import table_bytes, to_csv

pytestmark = pytest.mark.smoke


def _entries(envs: tuple[str, ...], models: tuple[str, ...]) -> list[dict[str, str]]:
    return [
        {
            "env": env,
            "model": model,
            "scores": layout.path(
                "scores", env=env, split="test", model=model, scorer="official_l2"
            ),
            **{
                k: layout.path(k, env=env, split="test") for k in ("costs", "anchors", "candidates")
            },
        }
        for env in envs
        for model in models
    ]


def _settings(smoke: Workflow) -> dict:
    config = load_yaml(smoke.repo / "config.yaml")
    return {**config["audits"], "seed": config["seed"]}


def _table(name: str) -> tuple[bytes, bytes]:
    csv, tex = (Path(layout.path(k, table=name)) for k in ("table_csv", "table_tex"))
    return csv.read_bytes(), tex.read_bytes()


def test_audit_tables_are_their_row_builders(smoke: Workflow, monkeypatch) -> None:
    monkeypatch.chdir(smoke.workdir)
    settings = _settings(smoke)
    official = rows.official_audits(_entries(("pusht", "metaworld"), ("local",)), settings)
    assert table_bytes(official, rows.OFFICIAL_AUDITS) == _table("official_audits")
    assert [r["env"] for r in official] == ["pusht", "metaworld"]
    assert all(0 <= r["wrong_rate"] <= 1 and r["useful"] <= r["anchors"] for r in official)
    mirage = rows.maze_mirage(_entries(("pointmaze", "wall"), ("local",)), settings)
    assert table_bytes(mirage, rows.MAZE_MIRAGE) == _table("maze_mirage")
    backbones = swap_backbones(load_yaml(smoke.repo / "config.yaml"))  # the local stand-ins
    swap = [
        {**e, "backbone": name, "label": b["label"], "key": b["key"]}
        for name, b in backbones.items()
        for e in _entries(("pusht", "metaworld"), (b["model"],))
    ]
    table = swap_rows.encoder_swap(swap, settings)
    assert table_bytes(table, swap_rows.ENCODER_SWAP) == _table("vjepa_encoder_swap")
    family = swap_rows.family_decomposition(swap)
    assert table_bytes(family, swap_rows.FAMILY_DECOMPOSITION) == _table("family_decomposition")


def test_repair_table_is_its_row_builder(smoke: Workflow, monkeypatch) -> None:
    monkeypatch.chdir(smoke.workdir)
    probe_envs = load_yaml(smoke.repo / "config.yaml")["probe"]["envs"]
    entries = [
        {
            "env": env,
            "costs": layout.path("costs", env=env, split="test"),
            "terminals": layout.path("terminals", env=env),
            "latent": layout.path(
                "scores", env=env, split="test", model="local", scorer="official_l2"
            ),
            **{
                n: layout.path("scores", env=env, split="test", model="probe", scorer=n)
                for n in ("probe", "hard_baseline", "context_alignment")
            },
        }
        for env in probe_envs
    ]
    table = repair_rows(entries, _settings(smoke))
    assert table_bytes(table, REPAIR) == _table("repair")
    hard = [r for r in table if r["method"] == "hard_baseline"]
    assert all("improvement_vs_hard" not in r for r in hard)  # TeX prints --- there
    assert b"---" in table_bytes(table, REPAIR)[1]


def test_undertraining_rows_are_sorted_by_env_and_epochs(smoke: Workflow, monkeypatch) -> None:
    monkeypatch.chdir(smoke.workdir)
    training = load_yaml(smoke.repo / "config.yaml")["scales"]["smoke"]["training"]
    sweep = [(training["predictor_epochs"], "local")]
    sweep += [(e, f"local_ep{e}") for e in training["undertraining_epochs"]]
    envs = ("metaworld", "pusht")
    heldout = {env: layout.path("heldout_losses", env=env, variant="dinov2") for env in envs}
    entries = [
        {**e, "epochs": epochs, "heldout": heldout[env]}
        for env in envs
        for epochs, model in reversed(sweep)
        for e in _entries((env,), (model,))
    ]
    table = rows.undertraining(entries, _settings(smoke))
    assert to_csv(table) == Path(layout.path("table_csv", table="undertraining")).read_bytes()
    keys = [(r["env"], r["predictor_epochs"]) for r in table]
    assert keys == sorted(keys)
    assert [r["shipped"] for r in table] == [e == training["predictor_epochs"] for _, e in keys]
    for env in envs:
        largest = [r for r in table if r["env"] == env][-1]  # compared with itself
        assert largest["regret_minus_largest"] == largest["wrong_minus_largest"] == 0.0
        assert largest["heldout_minus_largest"] == 0.0
        assert largest["better_budgets"] == "" and not largest["undertrained"]
        losses = tables.read("heldout_losses", heldout[env]).to_pandas()
        means = losses.groupby("predictor_epochs")["loss"].mean()
        for row in (r for r in table if r["env"] == env):  # each budget's own trajectories
            assert row["heldout_loss"] == pytest.approx(means[row["predictor_epochs"]], rel=1e-12)


def test_only_a_significantly_better_larger_budget_makes_one_undertrained() -> None:
    settings = {"level": 0.95, "resamples": 2000, "seed": 0}
    anchors = pd.DataFrame(
        {"anchor_id": range(40), "useful": [True] * 38 + [False] * 2, "wrong": 1.0}
    )
    larger = anchors.assign(top1_regret=np.linspace(0.0, 0.2, 40))
    noisy = anchors.assign(top1_regret=larger["top1_regret"] + np.tile([0.05, -0.05], 20))
    cells = rows._against_largest(rows._paired(noisy, larger, settings))
    assert cells["regret_minus_largest"] == pytest.approx(0.0, abs=1e-12)
    assert cells["regret_ci_low"] < 0 < cells["regret_ci_high"]
    assert cells["wrong_minus_largest"] == cells["wrong_ci_low"] == cells["wrong_ci_high"] == 0
    assert not rows._improves(rows._paired(noisy, larger, settings))  # indistinguishable
    assert rows._improves(
        rows._paired(anchors.assign(top1_regret=larger["top1_regret"] + 0.05), larger, settings)
    )
    overfit = anchors.assign(top1_regret=larger["top1_regret"] - 0.05)
    assert not rows._improves(rows._paired(overfit, larger, settings))  # the larger budget is worse
    assert rows._improves(
        rows._paired(larger, larger.assign(wrong=0.0), settings)
    )  # the wrong rate alone
    # the two non-useful anchors are left out: a difference there alone moves nothing
    off = larger.assign(top1_regret=larger["top1_regret"] + ([0.0] * 38 + [9.0, 9.0]))
    assert not rows._improves(rows._paired(off, larger, settings))


def test_typeset_cells() -> None:
    row = {"mean_top1_regret": 0.24349, "regret_ci_low": 0.2281, "regret_ci_high": 0.2569}
    assert rows.regret_cells(row) == {"regret": "0.243 [0.228, 0.257]"}
    cells = rows.MAZE_MIRAGE.cells(
        {"strong_mirage_anchors": 3, "useful": 8, "strong_mirage_rate": 0.375}
    )
    assert cells == {"mirage": "3/8", "pct": "37.5"}


def test_cost_sensitivity_table_is_its_row_builder(smoke: Workflow, monkeypatch) -> None:
    """The table is its rows; Wall's official cost (pixels) is our cost (pixels / 64) x 64,
    recomputed here from the two stored artifacts."""
    monkeypatch.chdir(smoke.workdir)
    envs = ("pusht", "metaworld", "pointmaze", "wall")
    entries = [
        {**e, "official_costs": layout.path("official_costs", env=e["env"], split="test")}
        for e in _entries(envs, ("local",))
    ]
    table = rows.cost_definition_sensitivity(entries, _settings(smoke))
    assert table_bytes(table, rows.COST_DEFINITION_SENSITIVITY) == _table(
        "cost_definition_sensitivity"
    )
    assert [r["env"] for r in table] == [e for e in envs for _ in range(3)]
    assert all(0 <= r["best_changed"] <= 1 and r["useful"] <= r["anchors"] for r in table)
    ours = pd.read_parquet(layout.path("costs", env="wall", split="test"))
    official = pd.read_parquet(layout.path("official_costs", env="wall", split="test"))
    np.testing.assert_allclose(official["official_cost"], 64 * ours["true_cost"], rtol=1e-12)


def test_data_stats_table_is_its_row_builder(smoke: Workflow, monkeypatch) -> None:
    monkeypatch.chdir(smoke.workdir)
    config = load_yaml(smoke.repo / "config.yaml")
    envs = sorted(
        set(config["scales"]["smoke"]["datasets"]) & {"pusht", "metaworld", "pointmaze", "wall"}
    )
    files = {env: layout.path("dataset_stats", env=env) for env in envs}
    table = stats_rows.data_stats_comparison(files, config["official"])
    assert table_bytes(table, stats_rows.DATA_STATS_COMPARISON) == _table("data_stats_comparison")
    dims = {"pusht": 2 + 4, "metaworld": 4 + 4, "pointmaze": 2 + 4, "wall": 2 + 2}
    assert len(table) == sum(dims[env] for env in envs)
