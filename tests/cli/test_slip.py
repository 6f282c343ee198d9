"""``rollerracer slip``: output, JSON, and one-line errors with exit status 2."""

from __future__ import annotations

import json

import pytest
from cli_helpers import assert_one_line_error, run


def test_no_slip(capsys):
    code, out, err = run(capsys, "slip", "--preset", "fig3", "--mu", "0.5", "--normal-loads",
                         "15", "15")  # fmt: skip
    assert code == 0 and err == ""
    assert out.strip() == "no slip before t_end = 50"


def test_slip_text(capsys):
    code, out, _ = run(capsys, "slip", "--preset", "fig10c", "--mu", "0.5", "--normal-loads",
                       "15", "15", "--t-end", "12")  # fmt: skip
    assert code == 0
    assert out.startswith("slip onset: t = 5.90")
    assert "wheel pair 1" in out and "|lambda1| = 7.5" in out and "mu N1 = 7.5" in out


def test_slip_json(capsys):
    code, out, _ = run(capsys, "slip", "--preset", "fig10c", "--mu", "0.5", "--normal-loads",
                       "40", "2", "--t-end", "12", "--json", "--rolling-friction")  # fmt: skip
    assert code == 0
    data = json.loads(out)
    assert data["slip"]["pair"] == 2
    assert data["slip"]["limit"] == 1.0
    assert data["include_rolling_friction"] is True
    code, out, _ = run(capsys, "slip", "--mu", "0.5", "--normal-loads", "15", "15", "--json")
    assert json.loads(out)["slip"] is None


@pytest.mark.parametrize(
    ("argv", "fragments"),
    [
        (["--mu", "0", "--normal-loads", "15", "15"], ["mu", "got 0.0"]),
        (["--mu", "-0.5", "--normal-loads", "15", "15"], ["mu", "got -0.5"]),
        (["--mu", "nan", "--normal-loads", "15", "15"], ["mu", "got nan"]),
        (["--mu", "x", "--normal-loads", "15", "15"], ["--mu", "'x'"]),
        (["--mu", "0.5", "--normal-loads", "-1", "15"], ["N1", "got -1.0"]),
        (["--mu", "0.5", "--normal-loads", "15", "-3"], ["N2", "got -3.0"]),
        (["--mu", "0.5", "--normal-loads", "15"], ["two numbers", "got 1"]),
        (["--mu", "0.5", "--normal-loads", "1", "2", "3"], ["two numbers", "got 3"]),
        (["--mu", "0.5"], ["--normal-loads"]),
        (["--normal-loads", "15", "15"], ["--mu"]),
        (["--mu", "0.5", "--normal-loads", "15", "15", "--t-end", "-1"], ["--t-end"]),
    ],
)
def test_errors(capsys, argv, fragments):
    code, out, err = run(capsys, "slip", *argv)
    assert out == ""
    assert_one_line_error(code, err, *fragments)
