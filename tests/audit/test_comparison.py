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


def test_a_key_may_stand_for_several_paper_rows_and_may_be_empty(tmp_path: Path) -> None:
    """The local V-JEPA-role stand-in is compared with each V-JEPA row; a released encoder's
    row only with its own; a row with no paper counterpart (empty key) with none."""
    path = tmp_path / "paper.csv"
    path.write_text(
        "table,paper_source,env,row,metric,paper_value,paper_model\n"
        "swap,Table 3,pusht,vjepa1_vitl16,hit@1,0.087,V-JEPA 1\n"
        "swap,Table 3,pusht,vjepa2_vitg16,hit@1,0.052,V-JEPA 2 G\n"
    )
    local = pd.DataFrame(
        {"env": ["pusht", "pusht"], "key": ["vjepa1_vitl16|vjepa2_vitg16", None],
         "hit@1": [0.25, 0.5], "model": ["local_vjepa", "local_random"]}
    )  # fmt: skip
    out = compare(read_paper(str(path)), {"swap": local})
    assert out["our_model"].tolist() == ["local_vjepa", "local_vjepa"]
    official = local.assign(key=["vjepa1_vitl16", "vjepa2_vitg16"], model=["v1", "g"])
    out = compare(read_paper(str(path)), {"swap": official})
    assert out[["row", "ours", "our_model"]].values.tolist() == [
        ["vjepa1_vitl16", 0.25, "v1"],
        ["vjepa2_vitg16", 0.5, "g"],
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


def test_a_table_with_several_models_gives_each_its_row(tmp_path: Path) -> None:
    """Table 6 holds the stand-in's and the end-to-end JEPA's rows: each is compared with the
    paper's cell, in the table's order."""
    path = tmp_path / "paper.csv"
    path.write_text(
        "table,paper_source,env,row,metric,paper_value,paper_model\n"
        "masking,Table 6,pointmaze,,k1_success,129,JEPA-WM\n"
    )
    ours = pd.DataFrame(
        {"env": ["pointmaze", "pusht", "pointmaze"], "model": ["local", "local", "lewm"],
         "k1_success": [3, 1, 17]}
    )  # fmt: skip
    out = compare(read_paper(str(path)), {"masking": ours})
    assert out[["ours", "our_model"]].values.tolist() == [[3, "local"], [17, "lewm"]]
