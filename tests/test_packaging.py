"""The README's commands, .ci/run and the package metadata stay consistent."""

from __future__ import annotations

import os
import re
import tomllib
from pathlib import Path

import pytest

import rollerracer

ROOT = Path(__file__).resolve().parents[1]
MAIN_COMMAND = (
    "python3 -m venv .venv && .venv/bin/pip install -e . && "
    ".venv/bin/rollerracer reproduce --out paper-figures"
)
TEST_COMMAND = (
    "python3 -m venv .venv && .venv/bin/pip install -e '.[test]' && .venv/bin/python -m pytest"
)


def test_readme_opens_with_the_two_commands():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = re.search(r"```\w*\n(.*?)```", text, re.S)
    assert block is not None and text.index("```") < text.index("\n## ")
    lines = block.group(1).splitlines()
    assert len(lines) == 4
    assert lines[0].startswith("#") and lines[2].startswith("#")
    assert lines[1] == MAIN_COMMAND and lines[3] == TEST_COMMAND


def test_ci_runs_the_readme_test_command():
    script = ROOT / ".ci" / "run"
    assert os.access(script, os.X_OK)
    text = script.read_text(encoding="utf-8")
    assert "set -euo pipefail" in text
    assert TEST_COMMAND in text
    assert "ruff check src tests" in text


def test_version_and_entry_point_match_pyproject():
    # the version is written once, in _version.py; pyproject.toml reads it from there
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert "version" in meta["project"]["dynamic"]
    assert meta["tool"]["setuptools"]["dynamic"]["version"] == {
        "attr": "rollerracer._version.__version__"}
    assert meta["project"]["scripts"]["rollerracer"] == "rollerracer.cli:main"


@pytest.mark.parametrize(
    "name",
    ["ReducedParams", "PhysicalParams", "Harmonic", "Fourier", "Control", "preset",
     "preset_names", "Preset", "Trajectory", "RollerRacerError", "ConfigError"],
)  # fmt: skip
def test_public_names(name):
    assert hasattr(rollerracer, name) and name in rollerracer.__all__


def test_readme_python_example_runs(tmp_path, monkeypatch, capsys):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    example = re.search(r"```python\n(.*?)```", text, re.S)
    assert example is not None and "rr.simulate(s)" in example.group(1)
    monkeypatch.chdir(tmp_path)
    names: dict = {}
    exec(compile(example.group(1), "README.md", "exec"), names)
    lines = capsys.readouterr().out.splitlines()
    # the two labels the comments of the example promise
    assert lines[0] == "preset fig5 dimensionless"
    assert lines[1] == "custom, from fig5 with k1=0.1, k2=0.1, b1=1, b2=1, t_end=200"
    assert (tmp_path / "fig5.csv").is_file()
    again = rollerracer.Scenario.load(tmp_path / "toy-on-a-floor.toml")
    assert again == names["toy"] and names["run"].column_units("v1") == "m/s"
    assert names["more"].t[0] == 200.0 and names["more"].t[-1] == 400.0
