"""Config validation: every violation is reported with its key, expectation and actual value."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from arcbench.infra.config import load_yaml, per_env, validate
from arcbench.infra.errors import ConfigError

REPO = Path(__file__).resolve().parents[2]
SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"


@pytest.fixture
def config() -> dict:
    return copy.deepcopy(load_yaml(REPO / "config.yaml"))


def _errors(config: dict) -> str:
    with pytest.raises(ConfigError) as info:
        validate(config, SCHEMA)
    return str(info.value)


def test_shipped_config_is_valid(config: dict) -> None:
    validate(config, SCHEMA)


def test_unknown_key_is_named_with_the_allowed_ones(config: dict) -> None:
    config["threds"] = {"fetch": 1}
    message = _errors(config)
    assert "unknown key(s) ['threds']" in message and "'threads'" in message


def test_wrong_type_and_bad_value_are_all_reported(config: dict) -> None:
    config["seed"] = "zero"
    config["scale"] = "huge"
    config["threads"]["fetch"] = 0
    message = _errors(config)
    assert "3 invalid setting(s)" in message
    assert "key 'seed': expected type integer, got 'zero'" in message
    assert "key 'scale': expected one of ['smoke', 'default', 'paper'], got 'huge'" in message
    assert "key 'threads.fetch': expected a number >= 1, got 0" in message


def test_bad_checkpoint_entry(config: dict) -> None:
    config["checkpoints"]["jepa_wm_wall"]["sha256"] = "not-a-hash"
    config["checkpoints"]["jepa_wm_pusht"]["url"] = "ftp://x"
    del config["checkpoints"]["dinov2_vits14"]["sha256"]
    message = _errors(config)
    assert "key 'checkpoints.jepa_wm_wall.sha256': expected a string matching" in message
    assert "key 'checkpoints.jepa_wm_pusht.url'" in message
    assert "key 'checkpoints.dinov2_vits14': missing required key(s) ['sha256']" in message


def test_command_line_strings_are_parsed_where_numbers_are_expected(config: dict) -> None:
    """`--config "fetch={'retries':1}"` reaches us as {'retries': '1'}."""
    config["fetch"]["retries"] = "1"
    config["fetch"]["backoff_s"] = "0.25"
    config["allow_unpinned"] = "true"
    validate(config, SCHEMA)
    assert config["fetch"] == {**config["fetch"], "retries": 1, "backoff_s": 0.25}
    assert config["allow_unpinned"] is True
    config["fetch"]["retries"] = "one"  # not a number: still reported, by key
    assert "key 'fetch.retries': expected type integer, got 'one'" in _errors(config)


def test_missing_and_mistyped_top_level_keys_are_named(config: dict) -> None:
    del config["scale"]
    config["locks"] = 7
    errors = _errors(config)
    assert "missing required key(s) ['scale']" in errors
    assert "key 'locks': expected type string, got 7" in errors


def _once_or_per_env(
    config: dict, parent: dict, name: str, key: str, once: float, metaworld: float, bad: str
) -> None:
    """`parent[name]` validates given once and per env, and a per-env mapping missing an env
    or holding a bad value is an error naming the key (`bad`: the expected-vs-actual text)."""
    parent[name] = once
    validate(config, SCHEMA)
    assert per_env(parent[name], "metaworld") == once
    parent[name] = {"pointmaze": once, "wall": once, "pusht": once, "metaworld": metaworld}
    validate(config, SCHEMA)
    assert per_env(parent[name], "metaworld") == metaworld
    del parent[name]["wall"]
    parent[name]["pusht"] = 0
    message = _errors(config)
    assert f"key '{key}': missing required key(s) ['wall']" in message
    assert f"key '{key}.pusht': {bad}" in message
    parent[name] = once


def test_training_budgets_are_set_once_or_per_env(config: dict) -> None:
    training = config["scales"]["default"]["training"]
    _once_or_per_env(
        config, training, "predictor_epochs", "scales.default.training.predictor_epochs",
        6, 20, "expected a number >= 1, got 0",
    )  # fmt: skip
    _once_or_per_env(
        config, config["local_models"], "predictor_lr", "local_models.predictor_lr",
        0.001, 0.003, "expected a number > 0, got 0",
    )  # fmt: skip
    training["undertraining_epochs"] = {"pusht": [1, 20], "metaworld": [1, 40]}
    validate(config, SCHEMA)
    assert per_env(training["undertraining_epochs"], "metaworld") == [1, 40]
    training["undertraining_epochs"] = {"pusht": [1, 1]}
    message = _errors(config)
    key = "key 'scales.default.training.undertraining_epochs"
    assert f"{key}': missing required key(s) ['metaworld']" in message
    assert f"{key}.pusht': " in message  # a repeated budget
