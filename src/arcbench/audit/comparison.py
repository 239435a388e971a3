"""The paper's numbers next to ours, cell by cell.

The paper's cells are transcribed once into `workflow/data/paper_numbers.csv` (table, where in
the paper, env, row key, metric, value, which model the paper used). Each is matched to our
table of the same name by env and, where the paper has several rows per env, by the row key:
the `key` column of ours where it has one (several columns in one, e.g. protocol and scorer),
else `backbone`, `scorer` or `method`. A key may name several paper rows, `|`-joined: a row
of ours that stands for each of them (the local V-JEPA-role stand-in for the paper's three
V-JEPA backbones). Nothing is matched by position.
"""

from __future__ import annotations

import pandas as pd

from arcbench.infra.errors import ArcbenchError

PAPER_COLUMNS = ("table", "paper_source", "env", "row", "metric", "paper_value", "paper_model")
ROW_KEYS = ("key", "backbone", "scorer", "method", "split")  # `key` where a table has one


def read_paper(path: str) -> pd.DataFrame:
    """The transcribed paper cells; a missing column is an error naming the file."""
    frame = pd.read_csv(path, dtype=str, keep_default_na=False)
    missing = [c for c in PAPER_COLUMNS if c not in frame.columns]
    if missing:
        raise ArcbenchError(f"{path}: missing column(s) {missing}; expected {list(PAPER_COLUMNS)}")
    return frame


def _ours(table: pd.DataFrame, env: str, row: str) -> pd.DataFrame:
    match = table[table["env"] == env]
    if row:
        key = next((k for k in ROW_KEYS if k in table.columns), None)
        if key is None:
            return match.iloc[0:0]
        keys = match[key].fillna("").astype(str)
        match = match[[row in k.split("|") for k in keys]]
    return match


def primary_rows(table: pd.DataFrame, objective: str) -> pd.DataFrame:
    """The rows of a closed-loop table that stand for the paper's: its models (not controls or
    floors, `kind`) under the primary objective, and the primary rows of a table with
    sensitivity rows (`role`). Any other table as it is."""
    keep = pd.Series(True, index=table.index)
    if "kind" in table.columns:
        keep &= (table["kind"] == "model") & (table["objective"] == objective)
    if "role" in table.columns:
        keep &= table["role"] == "primary"
    return table[keep]


def compare(paper: pd.DataFrame, ours: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """One row per paper cell and model of ours that has the cell (a table with rows of several
    models, such as Table 6 with the stand-in and the end-to-end JEPA, gives each its row, in
    the table's order): the paper's value and model, ours and our model (empty where our run has
    no such cell, e.g. an env not built at this scale)."""
    rows = []
    for cell in paper.itertuples(index=False):
        table = ours.get(cell.table)
        if table is None:
            raise ArcbenchError(
                f"paper cell of table '{cell.table}' has no table of ours; have {sorted(ours)}"
            )
        match = _ours(table, cell.env, cell.row)
        by_model = "model" in match and len(match)
        for model in match["model"].drop_duplicates() if by_model else [""]:
            mine = match[match["model"] == model] if by_model else match
            value = mine.iloc[0][cell.metric] if len(mine) and cell.metric in mine.columns else None
            rows.append(
                {
                    "table": cell.table,
                    "paper_source": cell.paper_source,
                    "env": cell.env,
                    "row": cell.row,
                    "metric": cell.metric,
                    "paper": cell.paper_value,
                    "ours": "" if value is None or pd.isna(value) else value,
                    "paper_model": cell.paper_model,
                    "our_model": model,
                }
            )
    return pd.DataFrame(rows)
