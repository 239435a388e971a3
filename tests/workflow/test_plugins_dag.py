"""Plug-ins in the DAG, on the session's smoke build: the two worked examples (the local JEPA-WM
through the plug-in protocol, a chance-level scorer) scored by the score rule and audited in
`plugin_audits`, the planner driving the JEPA-WM plug-in for Table 6's rows, and plug-ins that fail to import, return the wrong shape or NaN stopping with
an error that names them."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
from conftest import Workflow

EXAMPLES = {
    "jepa_wm": {
        "kind": "latent",
        "factory": "jepa_wm_plugin:build",
        "path": "examples",
        "inputs": {
            "encoder": "results/models/{env}/dinov2/encoder.pth",
            "predictor": "results/models/{env}/dinov2/predictor.pth",
        },
        "args": {"alpha": 0.1, "ctxt_window": 2},
        "closed_loop": True,  # the CEM planner drives it: Table 6's rows
    },
    "random": {"kind": "scorer", "factory": "random_scorer:build", "path": "examples"},
}
ENVS = ["pusht", "wall"]


def _with(smoke: Workflow, plugins: dict) -> Workflow:
    overlay = {**smoke.overlay, "plugins": plugins, "scoring": {"envs": ENVS}}
    overlay["closed_loop"] = {"envs": ["pointmaze"]}
    return Workflow(repo=smoke.repo, workdir=smoke.workdir, overlay=overlay)


def test_worked_examples_are_scored_and_audited_by_the_same_rules(smoke: Workflow) -> None:
    wf = _with(smoke, EXAMPLES)
    wf.snakemake("results/tables/plugin_audits.csv", "results/tables/plugin_masking.csv")
    for env in ENVS:  # the built-in path and the plug-in path give the same scores
        builtin = pq.read_table(
            smoke.workdir / f"results/scores/{env}/test/local/official_l2.parquet"
        )
        plugin = pq.read_table(
            wf.workdir / f"results/scores/{env}/test/plugin_jepa_wm/official_l2.parquet"
        )
        assert np.array_equal(builtin.column("score").to_numpy(), plugin.column("score").to_numpy())
        meta = {k.decode(): v.decode() for k, v in plugin.schema.metadata.items()}
        assert meta["model_source"] == "plug-in jepa_wm_plugin:build"
        audit = json.loads(
            (wf.workdir / f"results/audits/leakage/plugin_random/{env}.json").read_text()
        )
        assert audit["ok"] and len(audit["jobs"]) == 1
    table = pd.read_csv(wf.workdir / "results/tables/plugin_audits.csv")
    assert table["model"].str.startswith(("plugin_jepa_wm", "plugin_random")).all()
    assert len(table) == 2 * len(ENVS)
    print(table[["env", "model", "mean_top1_regret", "hit@1", "spearman"]].to_string())
    # the planner on the plug-in repeats the built-in model's episodes: the same Table 6 row
    ours = pd.read_csv(wf.workdir / "results/tables/plugin_masking.csv")
    builtin = pd.read_csv(smoke.workdir / "results/tables/masking.csv")
    builtin = builtin[(builtin["env"] == "pointmaze") & (builtin["model"] == "local")]
    builtin = builtin.reset_index(drop=True)
    assert list(ours["model"]) == ["plugin_jepa_wm"]
    # (a CSV keeps no dtype: a rate of 1 reads back as an integer in a one-row table)
    pd.testing.assert_frame_equal(
        ours.drop(columns="model"), builtin.drop(columns="model"), check_dtype=False
    )
    record = wf.arcbench("prov", "results/scores/pusht/test/plugin_random/plugin.parquet", "--json")
    assert json.loads(record.stdout)["job"]["rule"] == "score_plugin"


def test_a_plugin_that_fails_is_named_and_writes_nothing(smoke: Workflow, tmp_path: Path) -> None:
    (tmp_path / "bad.py").write_text(
        "import numpy as np\n"
        "class Short:\n    image_size = 16\n"
        "    def score(self, context, goal, candidate_actions):\n        return np.zeros(2)\n"
        "class NaN(Short):\n"
        "    def score(self, context, goal, candidate_actions):\n"
        "        return np.full(len(candidate_actions), np.nan)\n"
        "def short():\n    return Short()\n"
        "def nan():\n    return NaN()\n"
    )
    plugins = {
        name: {"kind": "scorer", "factory": factory, "path": str(tmp_path)}
        for name, factory in (
            ("missing", "bad:nothing"),
            ("short", "bad:short"),
            ("nan", "bad:nan"),
        )
    }
    wf = _with(smoke, plugins)
    targets = [f"results/scores/pusht/test/plugin_{name}/plugin.parquet" for name in plugins]
    assert wf.snakemake("--keep-going", *targets, check=False).returncode != 0
    logs = {
        n: (wf.workdir / f"logs/score_plugin/pusht/test/plugin_{n}.log").read_text()
        for n in plugins
    }
    assert "plug-in 'missing' (bad:nothing) failed to build" in logs["missing"]
    assert "plug-in 'short' returned scores of shape (2,) for anchor" in logs["short"]
    assert "plug-in 'nan' returned a non-finite score (nan)" in logs["nan"]
    assert not any((wf.workdir / t).exists() for t in targets)
