"""The CI templates in docs/ci/ are valid YAML, and every tactilemake command in them parses."""

from __future__ import annotations

import shlex
from pathlib import Path

import pytest
import yaml

from tactilemake.cli import _parser

CI = Path(__file__).resolve().parents[1] / "docs" / "ci"


def commands(data) -> list[str]:
    """Every ``tactilemake ...`` line of the templates' scripts."""
    if isinstance(data, dict):
        return [c for v in data.values() for c in commands(v)]
    if isinstance(data, list):
        return [c for v in data for c in commands(v)]
    if isinstance(data, str):
        return [line.strip() for line in data.splitlines() if line.strip().startswith("tactilemake ")]
    return []


@pytest.mark.parametrize("name", ["github-actions.yml", "gitlab-ci.yml"])
def test_templates_use_commands_that_exist(name):
    found = commands(yaml.safe_load((CI / name).read_text(encoding="utf-8")))
    words = {" ".join(shlex.split(c)[1:3]) for c in found}
    assert any("--shard" in c for c in found)
    assert "manifest merge" in words
    assert any(c.startswith("tactilemake verify-determinism") for c in found)
    for line in found:
        for var, value in (("${{ matrix.shard }}", "1"), ("$CI_NODE_INDEX", "1"), ("$CI_NODE_TOTAL", "4")):
            line = line.replace(var, value)
        _parser(raising=True).parse_args(shlex.split(line.split(" > ")[0])[1:])  # raises on an unknown option
