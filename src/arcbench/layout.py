"""The results layout: every path template of the workflow, and the role of each artifact.

One table, three users: the rules name their outputs and build their inputs from `PATHS`
(`workflow/rules/*.smk`), the leakage audit reads an opened file's role off its path
(`role_of`), and the CLI finds a stored pool through `path`. A path that matches no template
has the role `other`; a test checks that every file a build writes has a known one.

Roles are what the leakage audit reasons about: `costs` (true costs and executed terminals),
`anchors`, `candidates`, `scores`, `model`, `dataset`, `checkpoint`, `probe`, `episodes`
(closed-loop episodes and their trajectories), `audit`, `table`, `figure`, `report`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

RESULTS = "results"

# name -> (role, template). Wildcards in braces; a literal `test` is the locked split.
TEMPLATES: dict[str, tuple[str, str]] = {
    "checkpoint": ("checkpoint", "resources/checkpoints/{name}.pth"),
    "dataset": ("dataset", "results/datasets/{env}/data.npz"),
    "dataset_stats": ("dataset", "results/datasets/{env}/stats.json"),
    "anchors": ("anchors", "results/candidates/{env}/{split}/anchors.parquet"),
    "candidates": ("candidates", "results/candidates/{env}/{split}/candidates.parquet"),
    "costs": ("costs", "results/candidates/{env}/{split}/costs.parquet"),
    # the official evaluation's cost of the same terminals (arcbench.audit.cost_definitions)
    "official_costs": ("costs", "results/candidates/{env}/{split}/official_costs.parquet"),
    "encoder": ("model", "results/models/{env}/{variant}/encoder.pth"),
    "predictor": ("model", "results/models/{env}/{variant}/predictor.pth"),
    "predictor_epochs": ("model", "results/models/{env}/{variant}/predictor_ep{epochs}.pth"),
    # the local predictors' development data (a random stream of its own, never scored) and
    # each undertraining budget's held-out loss on it (arcbench.models.heldout)
    "dev_dataset": ("dataset", "results/datasets/{env}/development/data.npz"),
    "dev_dataset_stats": ("dataset", "results/datasets/{env}/development/stats.json"),
    "heldout_losses": ("model", "results/models/{env}/{variant}/heldout_losses.parquet"),
    # the end-to-end JEPA (arcbench.models.lewm): its own dataset, its two checkpoint files and
    # its training report; its development episodes (model selection, never a reported table)
    "lewm_dataset": ("dataset", "results/datasets/{env}/lewm/data.npz"),
    "lewm_dataset_stats": ("dataset", "results/datasets/{env}/lewm/stats.json"),
    "lewm_encoder": ("model", "results/models/{env}/lewm/lewm_encoder.pth"),
    "lewm_predictor": ("model", "results/models/{env}/lewm/lewm_predictor.pth"),
    "lewm_training": ("model", "results/models/{env}/lewm/training.json"),
    # the proprio-only control (arcbench.models.proprio_only): lewm's recipe without images
    "proprio_predictor": ("model", "results/models/{env}/proprio_only/proprio_predictor.pth"),
    "proprio_training": ("model", "results/models/{env}/proprio_only/training.json"),
    "lewm_dev": ("episodes", "results/closed_loop/development/{env}/{model}/episodes.parquet"),
    # the official encoder swap's predictor on a released frozen backbone
    "swap_predictor": ("model", "results/models/{env}/swap/{backbone}/predictor.pth"),
    "scores": ("scores", "results/scores/{env}/{split}/{model}/{scorer}.parquet"),
    "latent_features": ("probe", "results/probe/{env}/{split}/latent_features.npz"),
    "selection": ("probe", "results/probe/{env}/selection.json"),
    "alternatives": ("probe", "results/probe/{env}/test/alternatives.parquet"),
    "terminals": ("probe", "results/probe/{env}/test/predicted_terminals.parquet"),
    "episodes": ("episodes", "results/closed_loop/masking/{env}/{model}/episodes.parquet"),
    "trajectories": ("episodes", "results/closed_loop/masking/{env}/{model}/trajectories.npz"),
    "mirage_probe": ("episodes", "results/closed_loop/masking/{env}/{model}/mirage_probe.parquet"),
    # the same probe's regret under the official evaluation's cost (a sensitivity)
    "mirage_probe_official": (
        "episodes",
        "results/closed_loop/masking/{env}/{model}/mirage_probe_official.parquet",
    ),
    # one episode seed's share of a study (a job each; the study's files above merge them)
    "episodes_seed": (
        "episodes",
        "results/closed_loop/masking/{env}/{model}/seed{seed}/episodes.parquet",
    ),
    "trajectories_seed": (
        "episodes",
        "results/closed_loop/masking/{env}/{model}/seed{seed}/trajectories.npz",
    ),
    "cadence_episodes_seed": (
        "episodes",
        "results/closed_loop/cadence/{env}/{model}/seed{seed}/episodes.parquet",
    ),
    "cadence_trajectories_seed": (
        "episodes",
        "results/closed_loop/cadence/{env}/{model}/seed{seed}/trajectories.npz",
    ),
    "cadence_episodes": ("episodes", "results/closed_loop/cadence/{env}/{model}/episodes.parquet"),
    "cadence_trajectories": (
        "episodes",
        "results/closed_loop/cadence/{env}/{model}/trajectories.npz",
    ),
    "diagnosis": ("episodes", "results/closed_loop/diagnosis/{env}/{model}/episodes.parquet"),
    # the floor baselines (no model, no k) on a study's episodes: `masking` or `development`
    "floor_episodes": (
        "episodes",
        "results/closed_loop/floor/{study}/{env}/{baseline}/episodes.parquet",
    ),
    "floor_trajectories": (
        "episodes",
        "results/closed_loop/floor/{study}/{env}/{baseline}/trajectories.npz",
    ),
    # the closed-loop gap: the probe's training data (train prefixes executed), each planner's
    "gap_probe": ("probe", "results/closed_loop/gap/{env}/train_prefixes.npz"),
    "gap_episodes": (
        "episodes",
        "results/closed_loop/gap/{env}/{model}/{planner}/episodes.parquet",
    ),
    "gap_trajectories": (
        "episodes",
        "results/closed_loop/gap/{env}/{model}/{planner}/trajectories.npz",
    ),
    "reproducibility": ("audit", "results/audits/reproducibility.json"),
    "leakage": ("audit", "results/audits/leakage/{model}/{env}.json"),
    "leakage_all": ("audit", "results/audits/leakage.json"),
    "selection_audit": ("audit", "results/audits/selection.json"),
    "reruns": ("audit", "results/audits/reruns.json"),
    "table_csv": ("table", "results/tables/{table}.csv"),
    "table_tex": ("table", "results/tables/{table}.tex"),
    "figure_pdf": ("figure", "results/figures/{figure}.pdf"),
    "figure_png": ("figure", "results/figures/{figure}.png"),
    # the HTML report's result pages (a table's rows or a figure, caption, provenance)
    "report_page": ("report", "results/report/pages/{page}.html"),
    "summary": ("report", "results/summary.md"),
}

# The closed loop under a further objective of `closed_loop.objective` (the first keeps the
# paths above): the same artifacts in a folder of the objective's under the model's.
OBJECTIVE_ARTIFACTS = (
    "episodes",
    "trajectories",
    "mirage_probe",
    "mirage_probe_official",
    "episodes_seed",
    "trajectories_seed",
    "diagnosis",
    "lewm_dev",
)
for _name in OBJECTIVE_ARTIFACTS:
    _role, _template = TEMPLATES[_name]
    TEMPLATES[f"{_name}_objective"] = (
        _role,
        _template.replace("/{model}/", "/{model}/{objective}/"),
    )


def objective_artifact(artifact: str, primary: bool) -> str:
    """The template name of a closed-loop artifact under the primary objective (today's path)
    or under a further one (`<artifact>_objective`, with an `{objective}` wildcard)."""
    return artifact if primary else f"{artifact}_objective"


# A figure is drawn from the table of its name, unless named here (Figure 6 from Table 7).
FIGURE_TABLES = {"vjepa_replan_k": "vjepa_masking"}


def table_of(figure: str) -> str:
    """The table figure `figure` is drawn from."""
    return FIGURE_TABLES.get(figure, figure)


# For the rules: `PATHS.anchors` is the template string Snakemake matches wildcards against.
PATHS = SimpleNamespace(**{name: template for name, (_, template) in TEMPLATES.items()})
_WILDCARD = re.compile(r"\{(\w+)\}")


def path(artifact: str, results: str | Path = RESULTS, /, **wildcards: object) -> str:
    """The path of `artifact` (a template name) with its wildcards filled in, under another
    results folder if `results` is given (the CLI's `--results`); a missing wildcard is an
    error naming it. Positional-only, so that `name` can be a wildcard (the checkpoints')."""
    template = TEMPLATES[artifact][1]
    missing = set(_WILDCARD.findall(template)) - set(wildcards)
    if missing:
        raise KeyError(f"layout path '{artifact}' ({template}) needs {', '.join(sorted(missing))}")
    filled = template.format(**wildcards)
    if str(results) != RESULTS and filled.startswith(RESULTS + "/"):
        filled = str(Path(results) / filled.removeprefix(RESULTS + "/"))
    return filled


def _pattern(template: str) -> re.Pattern[str]:
    """A regex that matches the template's paths, anywhere after a `/` or at the start."""
    parts = _WILDCARD.split(template)
    body = "".join(
        re.escape(part) if i % 2 == 0 else f"(?P<{part}>[^/]+)" for i, part in enumerate(parts)
    )
    return re.compile(rf"(?:^|/){body}$")


_PATTERNS = tuple((name, role, _pattern(t)) for name, (role, t) in TEMPLATES.items())


@dataclass(frozen=True)
class Role:
    """The kind of an artifact and, where the path says, its env and split."""

    kind: str
    env: str | None = None
    split: str | None = None
    artifact: str | None = None  # the template name, None for `other`

    def as_dict(self) -> dict[str, str | None]:
        return {"role": self.kind, "env": self.env, "split": self.split}


def role_of(file: str) -> Role:
    """The role of a workflow path (`other` for anything outside the layout)."""
    for name, kind, pattern in _PATTERNS:
        match = pattern.search(file)
        if match:
            groups = match.groupdict()
            split = groups.get("split") or ("test" if "/test/" in TEMPLATES[name][1] else None)
            return Role(kind, groups.get("env"), split, name)
    return Role("other")
