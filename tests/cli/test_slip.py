"""``rollerracer slip``: output, JSON, and one-line errors with exit status 2."""

from __future__ import annotations

import json

import pytest
from cli_helpers import assert_one_line_error, run


def test_no_slip(capsys):
    code, out, err = run(capsys, "slip", "--preset", "fig3", "--mu", "0.5", "--normal-loads",
                         "15", "15")  # fmt: skip
    assert code == 0 and err == ""
    assert out.splitlines()[0] == "no slip before t_end = 50"
    # the floor of the check is part of the problem it reports (fig3 has none of its own)
    assert "problem: custom, from fig3 with mu=0.5, normal_loads=[15, 15]" in out
    assert "none suffices without friction" in out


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


def test_slip_json_echoes_the_problem_and_the_margins(capsys):
    from rollerracer.analysis.slip import slip_report
    from rollerracer.friction import Coulomb
    from rollerracer.presets import preset

    code, out, _ = run(capsys, "slip", "--preset", "fig9", "--set", "alpha=0.4", "--set",
                       "v1_0=0.2", "--mu", "0.5", "--normal-loads", "15", "10", "--t-end", "30",
                       "--json")  # fmt: skip
    assert code == 0
    data = json.loads(out)
    assert data["provenance"] == ("custom, from fig9 with alpha=0.4, v1_0=0.2, t_end=30, mu=0.5, "
                                  "normal_loads=[15, 10]")
    assert data["control"]["alpha"] == 0.4 and data["params"]["k1"] == 0.1
    assert data["initial"] == {"v1_0": 0.2, "psi_0": 0.0, "x_0": 0.0, "y_0": 0.0}
    p = preset("fig9").with_overrides({"alpha": 0.4, "v1_0": 0.2, "t_end": 30})
    report = slip_report(p.params, p.control, 30.0, 0.5, (15, 10), **p.initial)
    assert data["mu_needed"] == report.mu_needed
    # the scenario form of the library call is the same computation
    floor = Coulomb(0.5, normal_loads=(15, 10))
    assert slip_report(p.scenario.replace(floor=floor)).mu_needed == report.mu_needed
    assert data["margin"] == report.margin
    assert data["mu_needed_attractor"] == report.mu_needed_attractor
    assert data["mu_needed_attractor"] > 0


def test_slip_text_gives_the_margins(capsys):
    code, out, _ = run(capsys, "slip", "--preset", "fig9", "--mu", "0.5", "--normal-loads",
                       "15", "15")  # fmt: skip
    assert code == 0
    assert "margin: max |lambda_i|/(mu N_i) = " in out
    assert "mu needed never to slip over [0, 100]: " in out
    assert "mu needed for ever on the periodic attractor" in out


@pytest.mark.parametrize(
    ("argv", "fragments"),
    [
        (["--mu", "0", "--normal-loads", "15", "15"], ["mu", "got 0.0"]),
        (["--mu", "-0.5", "--normal-loads", "15", "15"], ["mu", "got -0.5"]),
        (["--mu", "nan", "--normal-loads", "15", "15"], ["mu", "got nan"]),
        (["--mu", "x", "--normal-loads", "15", "15"], ["--mu", "'x'"]),
        (["--mu", "0.5", "--normal-loads", "-1", "15"], ["N1", "got -1.0"]),
        (["--mu", "0.5", "--normal-loads", "15", "-3"], ["N2", "got -3.0"]),
        (["--mu", "0.5", "--normal-loads", "0", "15"], ["N1", "> 0", "got 0.0"]),
        (["--mu", "0.5", "--normal-loads", "15"], ["two numbers", "got (15.0,)"]),
        (["--mu", "0.5", "--normal-loads", "1", "2", "3"], ["two numbers", "got (1.0, 2.0, 3.0)"]),
        (["--mu", "0.5"], ["--normal-loads"]),
        (["--normal-loads", "15", "15"], ["--mu"]),
        (["--mu", "0.5", "--normal-loads", "15", "15", "--t-end", "-1"], ["--t-end"]),
    ],
)
def test_errors(capsys, argv, fragments):
    code, out, err = run(capsys, "slip", *argv)
    assert out == ""
    assert_one_line_error(code, err, *fragments)
