"""Paper cells matched to ours by table, env and row key (never by position)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from arcbench.audit.comparison import compare, read_paper
from arcbench.infra.errors import ArcbenchError


def test_cells_are_matched_by_env_and_row_key(tmp_path: Path) -> None:
    path = tmp_path / "paper.csv"
    path.write_text(
        "table,paper_source,env,row,metric,paper_value,paper_model\n"
        "swap,Table 3,pusht,vjepa,hit@1,0.087,V-JEPA 1\n"
        "swap,Table 3,pusht,dinov2,hit@1,0.052,DINOv2\n"
        "swap,Table 3,metaworld,dinov2,hit@1,0.0,DINOv2\n"
    )
    ours = pd.DataFrame(
        {"env": ["pusht", "pusht"], "backbone": ["dinov2", "vjepa"], "hit@1": [0.5, 0.25],
         "model": ["m-dino", "m-vjepa"]}
    )  # fmt: skip
    out = compare(read_paper(str(path)), {"swap": ours})
    assert out[["row", "paper", "ours", "our_model"]].values.tolist() == [
        ["vjepa", "0.087", 0.25, "m-vjepa"],
        ["dinov2", "0.052", 0.5, "m-dino"],
        ["dinov2", "0.0", "", ""],  # no MetaWorld row of ours: left empty, not invented
    ]


def test_bad_paper_file_and_unknown_table_are_errors(tmp_path: Path) -> None:
    path = tmp_path / "paper.csv"
    path.write_text("table,env\nx,pusht\n")
    with pytest.raises(ArcbenchError, match="missing column"):
        read_paper(str(path))
    path.write_text(
        "table,paper_source,env,row,metric,paper_value,paper_model\nnope,T,pusht,,x,1,m\n"
    )
    with pytest.raises(ArcbenchError, match="table 'nope' has no table of ours"):
        compare(read_paper(str(path)), {})
