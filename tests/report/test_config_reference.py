"""docs/configuration.md is generated from the schema, and every schema key is described."""

from __future__ import annotations

import copy

import yaml
from conftest import REPO

from arcbench.report.config_reference import render, undocumented

SCHEMA = yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())
CONFIG = yaml.safe_load((REPO / "config.yaml").read_text())


def test_every_schema_key_has_a_description() -> None:
    assert undocumented(SCHEMA) == []


def test_a_missing_description_is_found_wherever_it_is() -> None:
    schema = copy.deepcopy(SCHEMA)
    del schema["properties"]["fetch"]["properties"]["retries"]["description"]
    del schema["$defs"]["planner"]["properties"]["elites"]["description"]
    del schema["properties"]["official"]["properties"]["swap"]["properties"]["backbones"][
        "additionalProperties"
    ]["oneOf"][1]["properties"]["version"]["description"]
    found = undocumented(schema)
    assert "fetch.retries" in found and "official.swap.backbones.<name>.version" in found
    assert "scales.<.*>.closed_loop.planner.elites" in found


def test_the_configuration_page_is_generated_from_the_schema() -> None:
    page = (REPO / "docs/configuration.md").read_text()
    assert page == render(SCHEMA, CONFIG), (
        "docs/configuration.md is stale: python -m arcbench.report.config_reference "
        "> docs/configuration.md"
    )
    assert "| `official.envs.<.*>.data_stats` |" in page and '`"default"`' in page
