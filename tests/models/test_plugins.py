"""The plug-in protocol: config entries, source fingerprints, and the errors that name a plug-in
that fails to import, is not what its kind says, or returns the wrong shape or non-finite
scores."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from arcbench.infra.errors import ConfigError
from arcbench.models.plugin_specs import plugin_specs, source_files, source_fingerprint
from arcbench.models.plugins import PluginError, checked, load_plugin

REPO = Path(__file__).parents[2]
EXAMPLES = {
    "random": {"kind": "scorer", "factory": "random_scorer:build", "path": "examples",
               "args": {"seed": 3}},
    "jepa_wm": {"kind": "latent", "factory": "jepa_wm_plugin:build", "path": "examples",
                "inputs": {"encoder": "e", "predictor": "p"}},
}  # fmt: skip


def test_specs_resolve_paths_and_fingerprint_the_sources(tmp_path: Path) -> None:
    specs = plugin_specs({"plugins": EXAMPLES}, REPO)
    assert specs["random"].path == str(REPO / "examples") and specs["random"].args == {"seed": 3}
    assert source_files(specs["random"]) == [REPO / "examples" / "random_scorer.py"]
    (tmp_path / "mine.py").write_text("def build():\n    return 1\n")
    entry = {"kind": "scorer", "factory": "mine:build", "path": str(tmp_path)}
    spec = plugin_specs({"plugins": {"mine": entry}}, REPO)["mine"]
    before = source_fingerprint(spec)
    (tmp_path / "mine.py").write_text("def build():\n    return 2\n")
    assert source_fingerprint(spec) != before  # an edit to the plug-in re-scores it


def test_kind_defaults_to_a_latent_world_model() -> None:
    spec = plugin_specs({"plugins": {"x": {"factory": "m:build"}}}, REPO)["x"]
    assert spec.kind == "latent" and not spec.closed_loop


def test_bad_entries_are_config_errors_naming_the_plugin() -> None:
    with pytest.raises(ConfigError, match=r"plugins.x.factory is 'nocolon'"):
        plugin_specs({"plugins": {"x": {"kind": "scorer", "factory": "nocolon"}}}, REPO)
    clash = {"kind": "latent", "factory": "m:f", "inputs": {"anchors": "a"}}
    with pytest.raises(ConfigError, match=r"plugins.x.inputs may not be named \['anchors'\]"):
        plugin_specs({"plugins": {"x": clash}}, REPO)
    spec = plugin_specs({"plugins": {"x": {"kind": "scorer", "factory": "nosuch.mod:f"}}}, REPO)
    with pytest.raises(ConfigError, match=r"plug-in 'x': module nosuch.mod not found"):
        source_files(spec["x"])


def test_a_plugin_that_fails_or_is_not_its_kind_is_named(tmp_path: Path) -> None:
    (tmp_path / "broken.py").write_text("def build():\n    raise RuntimeError('no weights')\n")
    (tmp_path / "wrong.py").write_text("def build():\n    return object()\n")
    entries = {name: {"kind": "scorer", "factory": f"{name}:build", "path": str(tmp_path)}
               for name in ("broken", "wrong")}  # fmt: skip
    specs = plugin_specs({"plugins": entries}, REPO)
    with pytest.raises(PluginError, match=r"plug-in 'broken' \(broken:build\) failed to build"):
        load_plugin(specs["broken"], {})
    with pytest.raises(PluginError, match=r"plug-in 'wrong' .* kind 'scorer' .* CandidateScorer"):
        load_plugin(specs["wrong"], {})
    scorer = load_plugin(plugin_specs({"plugins": EXAMPLES}, REPO)["random"], {})
    obs = {"image": np.zeros((64, 64, 3), np.uint8), "proprio": np.zeros(4)}
    one, two = (scorer.score(obs, obs, np.zeros((5, 30, 2))) for _ in range(2))
    assert one.shape == (5,) and np.array_equal(one, two)


def test_scores_of_the_wrong_shape_or_not_finite_are_refused() -> None:
    assert checked("p", [1, 2, 3], 3, "for anchor 0").dtype == np.float64
    with pytest.raises(PluginError, match=r"'p' returned scores of shape \(2,\) for anchor 7"):
        checked("p", [1.0, 2.0], 3, "for anchor 7")
    with pytest.raises(
        PluginError, match=r"'p' returned a non-finite score \(nan\) .* candidate 1"
    ):
        checked("p", [1.0, np.nan, 0.0], 3, "for anchor 0")
