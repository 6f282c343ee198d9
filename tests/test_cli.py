"""The command line: help, version, one-line errors with exit status 2, presets, simulate."""

from __future__ import annotations

import importlib
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from cli_helpers import assert_one_line_error, run

import rollerracer
from rollerracer.cli import COMMANDS
from rollerracer.trajectory import REQUIRED_COLUMNS


def test_commands_are_registered_modules():
    assert {"presets", "simulate"} <= set(COMMANDS)
    for name in COMMANDS:
        assert callable(importlib.import_module(f"rollerracer.cli.{name}").register)


def test_top_level_help_and_version(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0 and "usage: rollerracer" in out
    for name in COMMANDS:
        assert name in out
    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.strip() == f"rollerracer {rollerracer.__version__}"


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_has_help_and_version(capsys, command):
    code, out, _ = run(capsys, command, "--help")
    assert code == 0 and f"usage: rollerracer {command}" in out
    assert len(out.splitlines()) > 3  # a real explanation, not just the usage line
    code, out, _ = run(capsys, command, "--version")
    assert code == 0 and out.strip() == f"rollerracer {rollerracer.__version__}"


def test_no_command_is_a_usage_error(capsys):
    code, _, err = run(capsys)
    assert_one_line_error(code, err, "a command is required")


@pytest.mark.parametrize(
    ("argv", "fragments"),
    [
        (["simulate", "--t-end", "-1"], ["--t-end", "-1.0"]),
        (["simulate", "--t-end", "0"], ["--t-end", "0.0"]),
        (["simulate", "--t-end", "abc"], ["'abc'"]),
        (["simulate", "--set", "t_end=-2"], ["t_end must be > 0, got -2.0"]),
        (["simulate", "--set", "M=-1"], ["M must be > 0, got -1.0"]),
        (["simulate", "--set", "M=0"], ["M must be > 0, got 0.0"]),
        (["simulate", "--set", "J1=0"], ["J1 must be > 0, got 0.0"]),
        (["simulate", "--set", "Omega=0"], ["Omega must be > 0, got 0.0"]),
        (["simulate", "--set", "Omega=-3"], ["Omega must be > 0, got -3.0"]),
        (["simulate", "--set", "alpha=nan"], ["alpha must be finite, got nan"]),
        (["simulate", "--set", "J2=inf"], ["J2 must be finite, got inf"]),
        (["simulate", "--set", "foo=1"], ["'foo'", "allowed keys: J1, J2, M", "t_end"]),
        (["simulate", "--set", "alpha"], ["KEY=VALUE", "'alpha'"]),
        (["simulate", "--preset", "fig99"], ["'fig99'", "fig3, fig4a"]),
        (["simulate", "--samples", "1"], ["--samples", "must be >= 2"]),
        (["simulate", "--rtol=-1e-3"], ["--rtol", "'-1e-3'"]),
        (["simulate", "--atol", "0"], ["--atol", "'0'"]),
        (["simulate", "--method", "Euler"], ["'Euler'", "DOP853"]),
        (["simulate", "--bogus"], ["--bogus"]),
        (["presets", "extra"], ["extra"]),
        (["nocommand"], ["'nocommand'"]),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, argv, fragments):
    code, _, err = run(capsys, *argv)
    assert_one_line_error(code, err, *fragments)


@pytest.mark.parametrize(
    ("text", "fragments"),
    [
        ("[params]\nM = = 1\n", ["bad.toml", "malformed TOML"]),
        ("[params]\nMass = 1\n", ["'Mass'", "allowed", "J1, J2, M"]),
        ("[control]\nalpha = 1\nfrequency = 2\n", ["'frequency'", "kind, alpha, Omega, beta"]),
        ("[params]\nM = -2.0\n", ["M must be > 0, got -2.0"]),
        ("t_end = -4.0\n", ["t_end must be > 0, got -4.0"]),
        ("[control]\nOmega = 0.0\n", ["Omega must be > 0, got 0.0"]),
    ],
)
def test_bad_config_is_one_line_exit_2(capsys, tmp_path, text, fragments):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    code, _, err = run(capsys, "simulate", "--config", str(path))
    assert_one_line_error(code, err, *fragments)


@pytest.mark.parametrize("relative", ["missing/t.csv", "afile/t.csv", "t.txt", "t"])
def test_unwritable_output_is_one_line_exit_2_and_leaves_no_file(capsys, tmp_path, relative):
    (tmp_path / "afile").write_text("x")
    target = tmp_path / relative
    code, _, err = run(capsys, "simulate", "--t-end", "1", "--out", str(target))
    assert_one_line_error(code, err, str(target))
    assert sorted(os.listdir(tmp_path)) == ["afile"]


def test_keyboard_interrupt_exits_130(capsys, monkeypatch):
    import rollerracer.cli.presets as presets_cmd

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(presets_cmd, "run", interrupted)
    code, _, err = run(capsys, "presets")
    assert code == 130 and len(err.splitlines()) == 1 and "Traceback" not in err


def test_library_error_inside_a_command_is_one_line(capsys, monkeypatch):
    import rollerracer.cli.presets as presets_cmd

    def failing(args):
        raise rollerracer.IntegrationError("step size underflow at t = 3.5")

    monkeypatch.setattr(presets_cmd, "run", failing)
    code, _, err = run(capsys, "presets")
    assert_one_line_error(code, err, "step size underflow at t = 3.5")


def test_presets_table(capsys):
    code, out, _ = run(capsys, "presets")
    assert code == 0
    lines = out.splitlines()
    assert lines[0].split()[:3] == ["name", "figure", "t_end"]
    names = [*rollerracer.preset_names(), *rollerracer.presets.hinge_preset_names(),
             *rollerracer.presets.chain_preset_names()]
    assert [line.split()[0] for line in lines[1:]] == names
    assert any(line.split()[0] == "fig6" and " 4000 " in line for line in lines)


def test_presets_table_lists_the_hinge_presets(capsys):
    # presets/hinge/*.toml are listed on a line of their own with their one-line description
    hinge = rollerracer.presets.hinge_preset_names()
    assert {"servo_fig3", "torque_fig9"} <= set(hinge)
    code, out, _ = run(capsys, "presets")
    assert code == 0
    rows = {line.split()[0]: line for line in out.splitlines()[1:]}
    for name in hinge:
        p = rollerracer.preset(name)
        assert name in rows and rows[name].rstrip().endswith(p.description)
        assert "\n" not in p.description


def test_presets_json(capsys):
    code, out, _ = run(capsys, "presets", "--json")
    assert code == 0
    data = json.loads(out)
    names = [*rollerracer.preset_names(), *rollerracer.presets.hinge_preset_names(),
             *rollerracer.presets.chain_preset_names()]
    assert [d["name"] for d in data] == names
    servo = data[names.index("servo_fig3")]
    assert servo["control"]["kind"] == "servo" and servo["control"]["kp"] == 400.0
    fig8 = data[rollerracer.preset_names().index("fig8")]
    assert fig8["params"]["M"] == 2.0 and fig8["control"]["beta"] == pytest.approx(np.pi / 2)


def test_console_entry_point_runs_as_a_module():
    result = subprocess.run(
        [sys.executable, "-m", "rollerracer", "simulate", "--set", "M=-1"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 2
    assert result.stderr == "rollerracer: error: M must be > 0, got -1.0\n"


# The tests below run the simulator (rollerracer.simulate, written separately).


def test_simulate_writes_csv_with_the_trajectory_columns(capsys, tmp_path):
    from rollerracer.trajectory import load_csv

    out = tmp_path / "t.csv"
    code, stdout, err = run(
        capsys, "simulate", "--preset", "fig3", "--t-end", "10", "--samples", "11",
        "--out", str(out),
    )  # fmt: skip
    assert code == 0, err
    assert "t.csv" in stdout
    data = load_csv(out)
    assert tuple(data)[: len(REQUIRED_COLUMNS)] == REQUIRED_COLUMNS
    np.testing.assert_allclose(data["t"], np.linspace(0.0, 10.0, 11), rtol=0, atol=1e-12)
    assert data["t"][-1] == 10.0
    assert data["v1"][0] == 0.0 and data["x"][0] == 0.0
    assert np.all(np.isfinite(np.column_stack(list(data.values()))))
    assert os.listdir(tmp_path) == ["t.csv"]


def test_simulate_netcdf_and_overrides(capsys, tmp_path):
    import xarray as xr

    out = tmp_path / "t.nc"
    code, _, err = run(
        capsys, "simulate", "--preset", "fig9", "--set", "alpha=0.5", "--t-end", "5",
        "--samples", "6", "--out", str(out),
    )  # fmt: skip
    assert code == 0, err
    with xr.open_dataset(out, engine="scipy") as ds:
        assert ds.sizes["t"] == 6 and float(ds["t"][-1]) == 5.0
        assert ds.attrs["control_alpha"] == 0.5 and ds.attrs["k1"] == 0.1


def test_simulate_summary(capsys):
    code, out, err = run(capsys, "simulate", "--preset", "fig3", "--t-end", "2", "--samples", "3")
    assert code == 0, err
    assert "J1=30" in out and "t_end:   2" in out
    final = [line for line in out.splitlines() if line.startswith("final:")]
    assert len(final) == 1 and all(k in final[0] for k in ("v1=", "psi=", "x=", "y="))
