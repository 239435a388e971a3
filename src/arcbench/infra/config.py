"""Configuration validation with messages that name the key, what was expected and what was found.

Snakemake's own `validate` reports the first jsonschema error in jsonschema's words; a researcher
who mistyped a key wants every problem at once, each as `key: expected ..., got ...`.
"""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from arcbench.infra.errors import ConfigError


def load_yaml(path: str | Path) -> Any:
    with open(path) as handle:
        return yaml.safe_load(handle)


def deep_merge(base: dict[str, Any], overlay: dict[str, Any]) -> dict[str, Any]:
    """`overlay` merged into a copy of `base`, recursively (as Snakemake merges --configfile)."""
    merged = dict(base)
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = value
    return merged


def load_config(paths: list[str | Path], schema_path: str | Path) -> dict[str, Any]:
    """config.yaml with overlays merged in order, validated."""
    config: dict[str, Any] = {}
    for path in paths:
        config = deep_merge(config, load_yaml(path) or {})
    validate(config, schema_path, source=" + ".join(str(p) for p in paths))
    return config


def per_env(value: Any, env: str) -> Any:
    """A setting given once for every env or per env (`predictor_epochs: 6` or
    `{pusht: 6, metaworld: 20, ...}`, likewise the sweep's epoch lists): the undertraining table
    sets each env's budget where that env's own numbers stop moving, and one env's need should
    not multiply another's cost."""
    return value[env] if isinstance(value, dict) else value


def swept_epochs(training: dict[str, Any], env: str) -> list[int]:
    """The undertraining sweep's epoch counts of one env, less its own budget (that predictor is
    the main one, trained once): what the DAG trains and what `arcbench estimate` scales."""
    shipped = per_env(training["predictor_epochs"], env)
    return [e for e in per_env(training["undertraining_epochs"], env) if e != shipped]


_SCALARS = {"integer": int, "number": (int, float), "boolean": bool}


def _types(schema: dict[str, Any]) -> set[str]:
    declared = schema.get("type", [])
    return {declared} if isinstance(declared, str) else set(declared)


def coerce_strings(config: Any, schema: dict[str, Any]) -> Any:
    """Parse string values where the schema expects a number or boolean, in place.

    `snakemake --config "fetch={'retries':1}"` hands nested values over as strings ('1');
    a string that reads (as YAML) as the expected type is taken as that value, anything else
    is left for validation to report."""
    if isinstance(config, dict):
        props = schema.get("properties", {})
        extra = schema.get("additionalProperties")
        for key, value in config.items():
            sub = props.get(key, extra if isinstance(extra, dict) else {})
            config[key] = coerce_strings(value, sub)
        return config
    wanted = _types(schema) & set(_SCALARS)
    if isinstance(config, str) and wanted and "string" not in _types(schema):
        with contextlib.suppress(yaml.YAMLError):
            parsed = yaml.safe_load(config)
            if any(isinstance(parsed, _SCALARS[t]) for t in wanted) and (
                isinstance(parsed, bool) == ("boolean" in wanted)
            ):
                return parsed
    return config


def validate(config: dict[str, Any], schema_path: str | Path, source: str = "config") -> None:
    """Raise `ConfigError` listing every violation of the schema, or return None. String
    values given on the command line are first parsed where a number or boolean is expected
    (`coerce_strings`, which updates `config`)."""
    schema = load_yaml(schema_path)
    coerce_strings(config, schema)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(
        validator.iter_errors(config), key=lambda e: (list(map(str, e.absolute_path)), e.validator)
    )
    if errors:
        lines = [f"{source}: {len(errors)} invalid setting(s) (schema {schema_path}):"]
        lines += [f"  - {describe(err)}" for err in errors]
        raise ConfigError("\n".join(lines))


def describe(err: jsonschema.ValidationError) -> str:
    """One violation as `key 'a.b': expected ..., got ...`."""
    key = ".".join(str(p) for p in err.absolute_path) or "<top level>"
    got = repr(err.instance)
    vv = err.validator_value
    match err.validator:
        case "additionalProperties":
            allowed = sorted(err.schema.get("properties", {}))
            unknown = sorted(set(err.instance) - set(allowed))
            return f"key '{key}': unknown key(s) {unknown}; expected one of {allowed}"
        case "required":
            missing = [k for k in vv if k not in err.instance]
            return f"key '{key}': missing required key(s) {missing}"
        case "type":
            return f"key '{key}': expected type {vv}, got {got}"
        case "enum":
            return f"key '{key}': expected one of {vv}, got {got}"
        case "minimum" | "exclusiveMinimum" | "maximum" | "exclusiveMaximum":
            op = {
                "minimum": ">=",
                "exclusiveMinimum": ">",
                "maximum": "<=",
                "exclusiveMaximum": "<",
            }[err.validator]
            return f"key '{key}': expected a number {op} {vv}, got {got}"
        case "pattern":
            return f"key '{key}': expected a string matching {vv!r}, got {got}"
        case "oneOf" | "anyOf":
            if err.context:  # say why the closest alternative failed (e.g. a bad sha256 pattern)
                return describe(jsonschema.exceptions.best_match(err.context))
            return f"key '{key}': expected one of {[s.get('type', s) for s in vv]}, got {got}"
        case _:
            return f"key '{key}': {err.message}"
