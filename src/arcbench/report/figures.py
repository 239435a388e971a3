"""The paper's figures, drawn from the result tables the workflow built.

A figure never recomputes a number: it reads the CSV of its table, so every bar traces to a table
row and, through `arcbench prov`, to the score tables behind it. Figures are drawn on a bare
`matplotlib.figure.Figure` with the Agg canvas (no pyplot state shared between figures) and saved
without timestamps or software strings, so the same table gives the same PDF and PNG bytes.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from arcbench.infra.errors import ArcbenchError

ENV_NAMES = {
    "pusht": "Push-T",
    "metaworld": "MetaWorld",
    "pointmaze": "PointMaze",
    "wall": "Wall",
    "umaze": "U-Maze",
    "fourrooms": "FourRooms",
}
SCORER_NAMES = {
    "official_l2": "raw latent (official L2)",
    "probe": "localizability probe",
    "hard_baseline": "hard baseline",
    "context_alignment": "context alignment",
    "terminal_euclidean": "terminal Euclidean",
    "terminal_manhattan": "terminal Manhattan",
}
DPI = 150
WRONG_HIT = ("wrong_rate", "hit@1")
REGRET = ("mean_top1_regret", "regret_ci_low", "regret_ci_high")


def read_table(path: str, columns: Sequence[str]) -> pd.DataFrame:
    """A result table with the columns a figure plots; a missing column or an empty table is an
    error naming the file, so a figure is never drawn from the wrong table."""
    frame = pd.read_csv(path)
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise ArcbenchError(
            f"{path}: missing column(s) {missing} for the figure; has {list(frame.columns)}"
        )
    if frame.empty:
        raise ArcbenchError(f"{path}: no rows to plot")
    return frame


def _label(name: str, names: dict[str, str]) -> str:
    return names.get(name, name)


def _rates(ax: Axes, frame: pd.DataFrame) -> None:
    """Grouped bars, per env, of the wrong-anchor rate and Hit@1 in percent."""
    x = np.arange(len(frame))
    width = 0.38
    for offset, column, label in (
        (-0.5, "wrong_rate", "wrong-anchor rate"),
        (0.5, "hit@1", "Hit@1"),
    ):
        ax.bar(x + offset * width, 100 * frame[column].to_numpy(float), width, label=label)
    ax.set_xticks(x, [_label(e, ENV_NAMES) for e in frame["env"]])
    ax.set_ylabel("% of anchors")
    ax.set_ylim(0, 122)  # headroom for the legend above the bars
    ax.set_yticks(range(0, 101, 20))
    ax.legend(frameon=False, loc="upper center", ncols=2)


def _regret_bars(ax: Axes, frame: pd.DataFrame, groups: str | None) -> None:
    """Mean top-1 regret with its 95% bootstrap interval, per env (and per `groups` value)."""
    envs = list(dict.fromkeys(frame["env"]))
    kinds = list(dict.fromkeys(frame[groups])) if groups else [None]
    width = 0.8 / len(kinds)
    for i, kind in enumerate(kinds):
        rows = frame if kind is None else frame[frame[groups] == kind]
        rows = rows.set_index("env").reindex(envs)
        mean = rows["mean_top1_regret"].to_numpy(float)
        err = np.stack(
            [
                mean - rows["regret_ci_low"].to_numpy(float),
                rows["regret_ci_high"].to_numpy(float) - mean,
            ]
        )
        x = np.arange(len(envs)) + (i - (len(kinds) - 1) / 2) * width
        label = None if kind is None else _label(kind, SCORER_NAMES)
        ax.bar(x, mean, width, yerr=err, capsize=4, label=label)
    ax.set_xticks(np.arange(len(envs)), [_label(e, ENV_NAMES) for e in envs])
    ax.set_ylabel("mean top-1 regret (95% CI)")
    if groups:
        ax.legend(frameon=False)


def _model_note(fig: Figure, frame: pd.DataFrame) -> None:
    """Name the audited model of every env under the figure, as the table rows do: a figure of
    locally trained stand-ins must not pass for one of the released checkpoints."""
    notes = [f"{_label(r.env, ENV_NAMES)}: {r.model}" for r in frame.itertuples(index=False)]
    fig.supxlabel("\n".join(notes), fontsize="small")


def official_audits(frame: pd.DataFrame) -> Figure:
    """Figure 1: wrong-anchor rate and Hit@1 (left), mean top-1 regret with CIs (right)."""
    fig = Figure(figsize=(9, 3.4), layout="constrained")
    left, right = fig.subplots(1, 2)
    _rates(left, frame)
    left.set_title("official L2 objective: ranking failures")
    _regret_bars(right, frame, None)
    right.set_title("mean top-1 regret")
    _model_note(fig, frame)
    return fig


def topology_stress(frame: pd.DataFrame) -> Figure:
    """The topology-stress figure: rates of terminal-Euclidean scoring (left), regret of every
    terminal-distance scorer with CIs (right), per layout under both anchor protocols."""
    fig = Figure(figsize=(11, 3.8), layout="constrained")
    left, right = fig.subplots(1, 2)
    # one bar group per layout x anchor protocol: the contrast of the protocols is the point
    frame = frame.assign(
        env=[
            f"{_label(e, ENV_NAMES)}\n{p.replace('_', '-')}"
            for e, p in zip(frame["env"], frame["protocol"], strict=True)
        ]
    )
    euclid = frame[frame["scorer"] == "terminal_euclidean"]
    if euclid.empty:
        raise ArcbenchError("topology-stress table has no terminal_euclidean rows to plot")
    _rates(left, euclid.reset_index(drop=True))
    left.set_title("terminal-Euclidean ranking")
    _regret_bars(right, frame, "scorer")
    right.set_title("mean top-1 regret")
    return fig


def cem_budget(frame: pd.DataFrame) -> Figure:
    """The CEM-budget figure: per domain, mean regret of each scorer's pick against the sample
    budget B, with its bootstrap interval as a band."""
    envs = list(dict.fromkeys(frame["env"]))
    fig = Figure(figsize=(4.5 * len(envs), 3.4), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(envs)))
    for ax, env in zip(axes, envs, strict=True):
        rows = frame[frame["env"] == env]
        for scorer in dict.fromkeys(rows["scorer"]):
            line = rows[rows["scorer"] == scorer].sort_values("budget")
            b = line["budget"].to_numpy(float)
            (drawn,) = ax.plot(
                b,
                line["mean_regret"].to_numpy(float),
                marker="o",
                label=_label(scorer, SCORER_NAMES),
            )
            low, high = line["ci_low"].to_numpy(float), line["ci_high"].to_numpy(float)
            ax.fill_between(b, low, high, color=drawn.get_color(), alpha=0.2)
        ax.set_xticks(sorted(set(rows["budget"])))
        ax.set_xlabel("sample budget B")
        ax.set_ylabel("mean regret vs the pool's best")
        ax.set_title(_label(env, ENV_NAMES))
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=4)
    return fig


def interval_errors(value: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Error-bar lengths [2, n] of intervals around values. An interval's end can sit a rounding
    error inside its value (a bound computed by a formula, a value read back from CSV), and
    matplotlib refuses a negative length, so the lengths are clipped at 0."""
    return np.clip(np.stack([value - low, high - value]), 0.0, None)


def _success_axes(ax, env: str, ks: list[int]) -> None:
    """The axes of a success-against-k panel (Figures 5 and 6)."""
    ax.set_xticks(ks)
    ax.set_xlabel("replan interval k (chunks)")
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(-2, 102)
    ax.set_title(_label(env, ENV_NAMES))


def primary_runs(rows: pd.DataFrame) -> pd.DataFrame:
    """Figure 5's runs: the models under the primary objective (the first model row's), not the
    attribution runs - further objectives, controls, floors (`channel_attribution.csv`)."""
    models = rows[rows["kind"] == "model"]
    return models[models["objective"] == models["objective"].iloc[0]] if len(models) else models


def replan_k(frame: pd.DataFrame) -> Figure:
    """Figure 5: success against the replan interval k per domain - the first seed's sweep as a
    line, the pooled k=1 / k=6 confirmation as markers with Wilson 95% intervals."""
    envs = list(dict.fromkeys(frame["env"]))
    fig = Figure(figsize=(4.2 * len(envs), 3.4), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(envs)))
    for ax, env in zip(axes, envs, strict=True):
        rows = primary_runs(frame[frame["env"] == env])
        sweep = rows[rows["group"] == "sweep"].sort_values("k")
        ax.plot(sweep["k"], 100 * sweep["rate"], marker="o", label="sweep (first seed)")
        conf = rows[rows["group"] == "confirmation"].sort_values("k")
        rate = 100 * conf["rate"].to_numpy(float)
        low, high = (100 * conf[c].to_numpy(float) for c in ("wilson_low", "wilson_high"))
        err = interval_errors(rate, low, high)
        ax.errorbar(conf["k"], rate, yerr=err, fmt="s", capsize=4, label="all seeds (Wilson 95%)")
        _success_axes(ax, env, sorted(set(rows["k"])))
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=2)
    return fig


def vjepa_replan_k(frame: pd.DataFrame) -> Figure:
    """Figure 6: success at k=1 and k=6 per domain and backbone, with the seed-level 95%
    intervals of Table 7."""
    envs = list(dict.fromkeys(frame["env"]))
    fig = Figure(figsize=(4.2 * len(envs), 3.4), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(envs)))
    for ax, env in zip(axes, envs, strict=True):
        rows = frame[frame["env"] == env]
        for i, row in enumerate(rows.itertuples(index=False)):
            rate = np.array([row.k1_rate, row.k6_rate]) * 100
            low = np.array([row.k1_ci_low, row.k6_ci_low]) * 100
            high = np.array([row.k1_ci_high, row.k6_ci_high]) * 100
            x = np.array([1, 6]) + (i - (len(rows) - 1) / 2) * 0.15  # side by side
            ax.errorbar(x, rate, yerr=interval_errors(rate, low, high), marker="o", capsize=3,
                        label=row.backbone)  # fmt: skip
        _success_axes(ax, env, [1, 6])
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=3)
    return fig


def frame_strips(
    axes: np.ndarray,
    frames: np.ndarray,
    goal: np.ndarray,
    steps: Sequence[int],
    labels: Sequence[str],
) -> None:
    """Rows of frames [R, n, H, W, 3] on a [R, n + 1] grid of axes, the goal image in the last
    column of the first row, steps as column titles and `labels` as row labels."""
    n = frames.shape[1]
    for r, label in enumerate(labels):
        for c in range(n + 1):
            ax = axes[r, c]
            ax.imshow(frames[r, c] if c < n else goal)
            ax.set_xticks([])
            ax.set_yticks([])
            if r == 0:
                ax.set_title("goal" if c == n else f"step {steps[c]}")
        axes[r, 0].set_ylabel(label)
        axes[r, n].set_visible(r == 0)


def render(fig: Figure) -> tuple[bytes, bytes]:
    """(PDF, PNG) bytes of a figure with no creation date or software string: same figure, same
    bytes."""
    pdf, png = io.BytesIO(), io.BytesIO()
    fig.savefig(
        pdf, format="pdf", metadata={"CreationDate": None, "Creator": None, "Producer": None}
    )
    fig.savefig(png, format="png", dpi=DPI, metadata={"Software": None})
    return pdf.getvalue(), png.getvalue()


# figure name (= the table it draws) -> (drawing function, columns it needs)
FIGURES = {
    "official_audits": (official_audits, ("env", "model", *WRONG_HIT, *REGRET)),
    "topology_stress": (topology_stress, ("env", "protocol", "scorer", *WRONG_HIT, *REGRET)),
    "cem_budget": (cem_budget, ("env", "budget", "scorer", "mean_regret", "ci_low", "ci_high")),
    "replan_k": (
        replan_k,
        ("env", "model", "objective", "kind", "group", "k", "rate", "wilson_low", "wilson_high"),
    ),
    "vjepa_replan_k": (
        vjepa_replan_k,
        ("env", "backbone", *(f"k{k}_{c}" for k in (1, 6) for c in ("rate", "ci_low", "ci_high"))),
    ),
}


def draw(name: str, table: str) -> tuple[bytes, bytes]:
    """(PDF, PNG) of figure `name` from its table file."""
    plot, columns = FIGURES[name]
    return render(plot(read_table(table, columns)))
