"""Figures: drawn from the table's numbers (bar heights, error bars, lines), deterministic bytes,
and clear errors for a table that is not the one a figure plots."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib.container import BarContainer, ErrorbarContainer
from PIL import Image

from arcbench.infra.errors import ArcbenchError
from arcbench.report import figures


def _audits() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "env": ["pusht", "metaworld"],
            "model": ["local (trained locally in this DAG, predictor ab12) + official_l2"] * 2,
            "mean_top1_regret": [0.25, 0.1],
            "regret_ci_low": [0.2, 0.05],
            "regret_ci_high": [0.3, 0.2],
            "wrong_rate": [0.9, 0.6],
            "hit@1": [0.1, 0.4],
        }
    )


def _bars(ax) -> list[BarContainer]:
    return [c for c in ax.containers if isinstance(c, BarContainer)]


def test_official_audits_plots_the_table_numbers() -> None:
    fig = figures.official_audits(_audits())
    left, right = fig.axes
    wrong, hit = _bars(left)
    assert [b.get_height() for b in wrong] == pytest.approx([90.0, 60.0])
    assert [b.get_height() for b in hit] == pytest.approx([10.0, 40.0])
    (regret,) = _bars(right)
    assert [b.get_height() for b in regret] == pytest.approx([0.25, 0.1])
    # the error bar of each regret bar spans exactly its CI
    (err,) = [c for c in right.containers if isinstance(c, ErrorbarContainer)]
    (segments,) = err.lines[2]
    spans = [tuple(seg[:, 1]) for seg in segments.get_segments()]
    assert spans == [pytest.approx((0.2, 0.3)), pytest.approx((0.05, 0.2))]
    assert "predictor ab12" in fig._supxlabel.get_text()  # the model source is named


def test_topology_stress_groups_regret_by_scorer_and_shows_both_protocols() -> None:
    rows = []
    for scorer, offset in (("terminal_euclidean", 0.0), ("terminal_manhattan", 1.0)):
        for env, protocol, regret in (("umaze", "wall_straddling", 1.4), ("umaze", "uniform", 3.1)):
            rows.append(
                {
                    "env": env,
                    "protocol": protocol,
                    "scorer": scorer,
                    "mean_top1_regret": regret + offset,
                    "regret_ci_low": regret + offset - 0.1,
                    "regret_ci_high": regret + offset + 0.1,
                    "wrong_rate": 1.0,
                    "hit@1": 0.0,
                }
            )
    fig = figures.topology_stress(pd.DataFrame(rows))
    left, right = fig.axes
    assert [b.get_height() for b in _bars(left)[0]] == pytest.approx([100.0, 100.0])
    euclid, manhattan = _bars(right)
    assert [b.get_height() for b in euclid] == pytest.approx([1.4, 3.1])
    assert [b.get_height() for b in manhattan] == pytest.approx([2.4, 4.1])
    labels = [t.get_text() for t in right.get_xticklabels()]
    assert labels == ["U-Maze\nwall-straddling", "U-Maze\nuniform"]
    with pytest.raises(ArcbenchError, match="no terminal_euclidean rows"):
        figures.topology_stress(pd.DataFrame(rows[2:]))


def test_cem_budget_draws_one_line_per_scorer_in_budget_order() -> None:
    rows = [
        {"env": env, "budget": b, "scorer": s, "mean_regret": r, "ci_low": r - 0.1, "ci_high": r}
        for env in ("pointmaze", "wall")
        for s, scale in (("probe", 1.0), ("official_l2", 2.0))
        for b, r in ((8, 0.2 * scale), (2, 0.8 * scale), (4, 0.5 * scale))
    ]
    fig = figures.cem_budget(pd.DataFrame(rows))
    assert len(fig.axes) == 2
    probe, latent = fig.axes[0].get_lines()
    assert list(probe.get_xdata()) == [2, 4, 8]
    assert list(probe.get_ydata()) == pytest.approx([0.8, 0.5, 0.2])
    assert list(latent.get_ydata()) == pytest.approx([1.6, 1.0, 0.4])


def test_same_table_gives_the_same_bytes_and_valid_files(tmp_path: Path) -> None:
    table = tmp_path / "official_audits.csv"
    _audits().to_csv(table, index=False)
    first = figures.draw("official_audits", str(table))
    assert first == figures.draw("official_audits", str(table))
    pdf, png = first
    assert pdf.startswith(b"%PDF") and b"CreationDate" not in pdf
    image = Image.open(io.BytesIO(png))
    assert image.format == "PNG" and image.size[0] > 500
    assert np.asarray(image).std() > 0  # something was drawn


def test_a_table_without_a_plotted_column_is_refused_by_name(tmp_path: Path) -> None:
    table = tmp_path / "official_audits.csv"
    _audits().drop(columns=["hit@1"]).to_csv(table, index=False)
    with pytest.raises(
        ArcbenchError, match=r"official_audits.csv: missing column\(s\) \['hit@1'\]"
    ):
        figures.draw("official_audits", str(table))
    _audits().iloc[0:0].to_csv(table, index=False)
    with pytest.raises(ArcbenchError, match="no rows to plot"):
        figures.draw("official_audits", str(table))


def test_interval_errors_clip_a_bound_a_rounding_error_inside_its_value() -> None:
    """A bound a rounding error inside its value gives a bar of length 0, not an error."""
    import numpy as np

    from arcbench.report.figures import interval_errors

    got = interval_errors(np.array([0.0, 50.0]), np.array([1e-15, 40.0]), np.array([20.0, 60.0]))
    assert (got >= 0).all() and got.tolist() == [[0.0, 10.0], [20.0, 10.0]]
