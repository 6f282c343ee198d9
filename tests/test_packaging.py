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
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert meta["project"]["version"] == rollerracer.__version__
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
    assert example is not None and "rr.simulate(p.params, p.control, p.t_end, **p.initial)" in (
        example.group(1)
    )
    monkeypatch.chdir(tmp_path)
    exec(compile(example.group(1), "README.md", "exec"), {})
    t_end, x_end = capsys.readouterr().out.splitlines()[-1].split()
    assert float(t_end) == rollerracer.preset("fig5").t_end and float(x_end) != 0.0
    assert (tmp_path / "fig5.csv").is_file()
