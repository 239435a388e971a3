"""The topology stress in the smoke DAG: each layout under both anchor protocols, and the
paper's Table 5 paired with the wall-straddling rows."""

from __future__ import annotations

import pandas as pd
import pytest
from conftest import Workflow

pytestmark = pytest.mark.smoke


def test_each_layout_is_audited_under_both_protocols(smoke: Workflow) -> None:
    table = pd.read_csv(smoke.workdir / "results/tables/topology_stress.csv")
    cells = set(zip(table["env"], table["protocol"], table["scorer"], strict=True))
    assert cells == {
        (env, protocol, scorer)
        for env in ("umaze", "fourrooms")
        for protocol in ("uniform", "wall_straddling")
        for scorer in ("terminal_euclidean", "terminal_manhattan")
    }
    assert "wall-straddling" in (smoke.workdir / "results/tables/topology_stress.tex").read_text()


def test_the_paper_comparison_pairs_table_5_with_the_wall_straddling_rows(smoke: Workflow) -> None:
    comparison = pd.read_csv(smoke.workdir / "results/tables/paper_comparison.csv", dtype=str)
    table5 = comparison[comparison["table"] == "topology_stress"]
    assert len(table5) == 28 and set(table5["row"].str.split().str[0]) == {"wall_straddling"}
    assert (table5["ours"].fillna("") != "").all()  # every paper cell has ours beside it
    ours = pd.read_csv(smoke.workdir / "results/tables/topology_stress.csv")
    straddling = ours[(ours["protocol"] == "wall_straddling") & (ours["env"] == "umaze")]
    euclid = straddling[straddling["scorer"] == "terminal_euclidean"].iloc[0]
    cell = table5[(table5["env"] == "umaze") & (table5["metric"] == "wrong_rate")
                  & (table5["row"] == "wall_straddling terminal_euclidean")]  # fmt: skip
    assert float(cell["ours"].iloc[0]) == pytest.approx(euclid["wrong_rate"], rel=1e-5)
