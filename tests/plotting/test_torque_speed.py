"""The torque-speed figure: what is drawn is the per-period reduction, in the run's units."""

from __future__ import annotations

import numpy as np
import pytest
from cli_helpers import assert_one_line_error, run
from matplotlib.figure import Figure

import rollerracer as rr
from rollerracer.analysis.energy import energy_units, per_period_energy
from rollerracer.errors import InvalidParameterError
from rollerracer.plotting.figures import plot_torque_speed


@pytest.fixture(scope="module")
def fig9_periods():
    p = rr.preset("fig9")
    T = p.control.period
    traj = rr.simulate(p.params, p.control, 12 * T, t_eval=np.linspace(0, 12 * T, 12 * 128 + 1))
    return per_period_energy(traj)


def _axes():
    return Figure().subplots()


def test_draws_peak_torque_and_mean_power_against_the_mean_speed(fig9_periods):
    ax = plot_torque_speed(fig9_periods, _axes())
    (peak,) = ax.get_lines()
    twin = next(a for a in ax.get_shared_x_axes().get_siblings(ax) if a is not ax)
    power = twin.get_lines()[0]
    assert np.array_equal(peak.get_xdata(), fig9_periods["mean_v1"])
    assert np.array_equal(peak.get_ydata(), fig9_periods["peak_torque"])
    assert np.array_equal(power.get_xdata(), fig9_periods["mean_v1"])
    assert np.array_equal(power.get_ydata(), fig9_periods["mean_power"])
    assert "[1]" in ax.get_xlabel() and "[1]" in ax.get_ylabel() and "[1]" in twin.get_ylabel()


def test_si_labels(fig9_periods):
    ax = plot_torque_speed(fig9_periods, _axes(), units=energy_units(True))
    twin = next(a for a in ax.get_shared_x_axes().get_siblings(ax) if a is not ax)
    assert "[m/s]" in ax.get_xlabel() and "[N m]" in ax.get_ylabel()
    assert "[W]" in twin.get_ylabel()


def test_refuses_arrays_of_different_lengths(fig9_periods):
    bad = {**fig9_periods, "mean_power": fig9_periods["mean_power"][:-1]}
    with pytest.raises(InvalidParameterError, match="11"):
        plot_torque_speed(bad, _axes())


def test_cli_torque_speed(capsys, tmp_path):
    out = tmp_path / "ts.png"
    code, text, err = run(capsys, "plot", "--preset", "fig9", "--t-end", 30,
                          "--quantity", "torque_speed,v1", "--out", out)  # fmt: skip
    assert code == 0, err
    assert out.stat().st_size > 0 and "torque_speed" in text


def test_cli_torque_speed_needs_a_complete_period(capsys, tmp_path):
    code, _, err = run(capsys, "plot", "--preset", "fig9", "--t-end", 3,
                       "--quantity", "torque_speed", "--out", tmp_path / "ts.png")  # fmt: skip
    assert_one_line_error(code, err, "no complete period")
