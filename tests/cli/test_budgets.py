"""--max-steps, --max-periods, --max-work: the engines' work budgets on the command line.

Each option reaches the engine (or analyze) that owns it: the refusal quotes the value given
and names the option that raises it; a budget the chosen engine does not have is refused, as
are bad values (one line, exit 2).
"""

from __future__ import annotations

import argparse

import pytest
from cli_helpers import assert_one_line_error, run

from rollerracer.cli.common import budget_hint

FIG3 = ("--preset", "fig3", "--t-end", "50", "--samples", "11")


@pytest.mark.parametrize(
    ("command", "option", "value", "quoted"),
    [
        # fig3 over t = 50 takes a few hundred DOP853 steps (nfev ~ 360 for t = 5), far above 20
        ("simulate", "--max-steps", 20, "max_steps=20"),
        # 50 / T = 7.96 periods of the fig3 control (T = 2 pi / Omega, Omega = 1)
        ("simulate", "--max-periods", 2, "max_periods=2"),
        # the planar quadratures of 8 periods need at least 8 x 48 nodes, far above 100
        ("simulate", "--max-work", 100, "max_work=100"),
        ("analyze", "--max-periods", 2, "max_periods=2"),
        ("analyze", "--max-work", 100, "max_work=100"),
    ],
)
def test_a_budget_reaches_its_engine_and_the_refusal_names_the_option(
        capsys, command, option, value, quoted):
    code, out, err = run(capsys, command, *FIG3[:4], option, value)
    assert_one_line_error(code, err, quoted, f"(on the command line: {option} N)")
    assert out == ""


def test_a_raised_budget_lets_the_same_run_through(capsys):
    code, _, err = run(capsys, "simulate", *FIG3, "--max-steps", 20)
    assert code == 2 and "max_steps=20" in err
    code, out, err = run(capsys, "simulate", *FIG3, "--max-steps", "1e5")
    assert code == 0, err
    assert "engine=ode" in out  # auto picks the engine that has the option


@pytest.mark.parametrize(
    ("options", "fragments"),
    [
        (("--engine", "periodic", "--max-steps", 100), ("'periodic' engine has no option "
                                                        "'max_steps'",)),
        (("--engine", "ode", "--max-periods", 100), ("'ode' engine has no option "
                                                    "'max_periods'",)),
        (("--engine", "ode", "--max-work", 100), ("'ode' engine has no option 'max_work'",)),
        (("--max-steps", 100, "--max-work", 100), ("no engine can run this problem",
                                                    "max_steps", "max_work")),
    ],
)
def test_a_budget_the_engine_does_not_have_is_refused(capsys, options, fragments):
    code, _, err = run(capsys, "simulate", *FIG3, *options)
    assert_one_line_error(code, err, *fragments)


def test_a_skidding_run_takes_the_step_budget(capsys):
    """The skidding engine shares the one step budget of the driver (it had none before)."""
    code, _, err = run(capsys, "simulate", "--preset", "toy", "--t-end", "1", "--mu", "0.3",
                       "--max-steps", 1000)
    assert code == 0 and err == ""
    code, _, err = run(capsys, "simulate", "--preset", "toy", "--t-end", "1", "--mu", "0.3",
                       "--max-steps", 3)
    assert_one_line_error(code, err, "max_steps", "--max-steps")


def test_a_torque_driven_analysis_refuses_the_period_map_budgets(capsys):
    code, _, err = run(capsys, "analyze", "--preset", "torque_fig9", "--t-end", "5",
                       "--max-work", 1000)
    assert_one_line_error(code, err, "--max-work", "torque-driven")


@pytest.mark.parametrize("option", ["--max-steps", "--max-periods", "--max-work"])
@pytest.mark.parametrize("value", ["0", "-3", "1.5", "abc", "nan", "inf", "1e400", ""])
def test_bad_budget_values_are_one_line_errors(capsys, option, value):
    code, _, err = run(capsys, "simulate", *FIG3, f"{option}={value}")
    assert_one_line_error(code, err, option)


def test_analyze_has_no_step_budget(capsys):
    code, _, err = run(capsys, "analyze", *FIG3[:4], "--max-steps", 10)
    assert_one_line_error(code, err, "unrecognized arguments: --max-steps")


def test_the_hint_appears_only_where_the_command_has_the_option():
    assert budget_hint("max_steps", argparse.Namespace(max_steps=None)) == (
        " (on the command line: --max-steps N)")
    assert budget_hint("max_steps", argparse.Namespace(max_work=None)) == ""
    assert budget_hint("max_steps", None) == ""
