"""``simulate --mu`` with a torque-driven hinge: the toy racer under a servo or a torque."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_helpers import assert_one_line_error, run

from rollerracer.trajectory import csv_metadata, load_csv

SERVO = """
[control]
kind = "servo"
kp = 50.0
kd = 2.0

[control.reference]
kind = "harmonic"
alpha = 0.5
Omega = 6.283185307179586
"""
FOLDING_TORQUE = """
[control]
kind = "torque"
amplitude = 5.0
Omega = 6.283185307179586
"""


@pytest.fixture
def config(tmp_path):
    def write(text, name="control.toml"):
        path = tmp_path / name
        path.write_text(text)
        return path

    return write


def test_simulate_servo_with_mu_runs_the_skidding_engine(capsys, tmp_path, config):
    out = tmp_path / "servo.csv"
    code, text, _ = run(capsys, "simulate", "--preset", "toy", "--config", config(SERVO),
                        "--mu", 0.05, "--set", "v1_0=1.0", "--t-end", 2, "--samples", 201,
                        "--out", out)  # fmt: skip
    assert code == 0 and "201 rows" in text
    data, meta = load_csv(out), csv_metadata(out)
    assert meta["engine"] == "skidding" and meta["control_kind"] == "servo"
    for name in ("slip1", "slip2", "s1", "s2", "torque", "power", "kinetic_energy", "work",
                 "dissipated", "skid_dissipation", "phi11", "phi22"):  # fmt: skip
        assert name in data, name
    assert set(np.unique(data["slip2"])) == {0.0, 1.0}  # the front pair skids and re-grips
    assert data["skid_dissipation"][-1] > 0
    assert np.ptp(data["phi"]) > 0.5  # the hinge angle is a coordinate, moved by the servo


def test_simulate_servo_summary(capsys, config):
    code, text, _ = run(capsys, "simulate", "--preset", "toy", "--config", config(SERVO),
                        "--mu", 0.3, "--t-end", 1, "--samples", 11)  # fmt: skip
    assert code == 0
    assert "engine=skidding" in text and "control: servo" in text and "N1=" in text


@pytest.mark.parametrize(
    ("argv", "fragments"),
    [
        (("--mu", -0.2), ("mu must be >= 0", "-0.2")),
        (("--mu", 0.3, "--normal-loads", 10, 0), ("N2", "0.0")),
        (("--mu", 0.3, "--engine", "torque"), ("friction",)),
        (("--mu", 0.3, "--set", "kp=-1"), ("kp must be > 0", "-1")),
    ],
)
def test_bad_torque_skidding_input_is_one_line_and_exit_2(capsys, config, argv, fragments):
    code, _, err = run(capsys, "simulate", "--preset", "toy", "--config", config(SERVO), *argv)
    assert_one_line_error(code, err, *fragments)


def test_reduced_only_servo_preset_is_refused(capsys):
    code, _, err = run(capsys, "simulate", "--preset", "servo_fig3", "--mu", 0.3,
                       "--normal-loads", 5, 5)  # fmt: skip
    assert_one_line_error(code, err, "reduced only")


def test_analyze_servo_with_mu_gives_the_speed_law(capsys, config):
    code, text, _ = run(capsys, "analyze", "--preset", "toy", "--config", config(SERVO),
                        "--mu", 0.1, "--set", "v1_0=1.0", "--periods", 10, "--t-end", 1,
                        "--json")  # fmt: skip
    assert code == 0
    data = json.loads(text)
    skidding = data["skidding"]
    assert skidding["mu"] == 0.1 and skidding["periods"] == 10
    assert skidding["kind"] in ("terminal", "growing")  # it skids: not "no slip"
    assert skidding["slip_fraction_2"] > 0.5 and skidding["switches_last_period"] > 0
    assert "whole_run" in data  # the hinge's energy summary is still there


def test_slip_refuses_a_torque_control_in_one_line(capsys, config):
    code, _, err = run(capsys, "slip", "--preset", "toy", "--config", config(SERVO), "--mu", 0.3)
    assert_one_line_error(code, err, "prescribed hinge angle", "simulate --mu")


def test_folding_torque_stops_with_one_line(capsys, config):
    code, _, err = run(capsys, "simulate", "--preset", "toy", "--config",
                       config(FOLDING_TORQUE), "--mu", 0.3, "--t-end", 5)  # fmt: skip
    assert_one_line_error(code, err, "singular angle")


def test_folding_torque_without_a_floor_ends_with_a_note(capsys, config):
    """Rolling (no --mu), the torque engine ends the run at the singular angle: exit 0, the
    rows up to there, and one note on stderr that says where and why."""
    code, out, err = run(capsys, "simulate", "--preset", "toy", "--config",
                         config(FOLDING_TORQUE), "--t-end", 5)  # fmt: skip
    assert code == 0 and "final:" in out
    (note,) = err.splitlines()
    assert note.startswith("rollerracer: note: the run stopped at t = ")
    assert "S1 = c1 cos phi + c2 = 0" in note
