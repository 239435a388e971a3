"""The closed-loop studies' params from the config: per-env entries, raw CEM paired with every
planner, and no heavy import at the Snakefile's parse time."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from arcbench.infra.config import load_yaml
from arcbench.infra.errors import ConfigError
from arcbench.planning.cem import CEMConfig
from arcbench.planning.gap import GapSpec
from arcbench.planning.params import gap_params, study_params

REPO = Path(__file__).resolve().parents[2]
CEM = {"iterations": 2, "samples": 8, "elites": 3, "horizon": 6}


def test_study_params_are_per_env_and_a_missing_entry_names_its_key() -> None:
    config = load_yaml("config.yaml")
    config["scale"] = "default"
    assert study_params(config, "metaworld")["steps"] == 100  # the official mw-reach-wall route
    assert study_params(config, "pointmaze")["steps"] == 30
    del config["scales"]["default"]["closed_loop"]["episodes"]["wall"]
    wanted = "'scales.default.closed_loop.episodes': expected an entry for closed-loop env 'wall'"
    with pytest.raises(ConfigError, match=re.escape(wanted)):
        study_params(config, "wall")


def _config(counts: dict) -> dict:
    return {"scale": "smoke", "gap": {"k": 1, "planners": {"raw": 0.0, "mix25": 0.25}},
            "scales": {"smoke": {"gap": {"episodes": counts}}}}  # fmt: skip


def test_gap_params_pair_every_planner_with_raw_cem() -> None:
    study = {"env": "pointmaze", "seeds": [100], "steps": 30, "objective": "official_l2",
             "planner": CEM}  # fmt: skip
    params = gap_params(_config({"raw": 2, "mix25": 1}), study, "mix25")
    assert GapSpec.from_params(params) == GapSpec(
        env="pointmaze", planner="mix25", weight=0.25, seeds=(100,), episodes=1, k=1, steps=30,
        objective="official_l2", cem=CEMConfig(**CEM))  # fmt: skip
    with pytest.raises(ConfigError, match=r"scales.smoke.gap.episodes.*'raw' must run at least"):
        gap_params(_config({"raw": 1, "mix25": 2}), study, "raw")
    with pytest.raises(ConfigError, match=r"scales.smoke.gap.episodes.*expected an entry"):
        gap_params(_config({"raw": 1}), study, "raw")


def test_the_snakefile_parse_imports_no_torch_sklearn_or_simulator() -> None:
    """Every `snakemake` run parses the Snakefile (on SLURM, once per job): the imports of
    common.smk must stay config-only, not pull torch, scikit-learn, scipy or a simulator."""
    text = (REPO / "workflow/rules/common.smk").read_text()
    block = text[text.index("try:\n") + 5 : text.index("except ImportError")]
    imports = "\n".join(line.strip() for line in block.splitlines() if line.strip())
    heavy = ("torch", "sklearn", "scipy", "mujoco", "metaworld", "pymunk", "gymnasium")
    check = f"import sys\n{imports}\nprint(sorted(m for m in {heavy!r} if m in sys.modules))"
    proc = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"
