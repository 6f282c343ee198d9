"""The hinge at the operating point (analyze()'s ``energy``) against independent routes.

* Viscous friction: a long direct ODE run from rest (``simulate``, engine ode, rtol 1e-11),
  whose last period is on the attractor to far below the tolerances (the Floquet multiplier
  contracts |v1 - Q| by ``mu`` per period); that period's torque, power and v1 samples are
  integrated by scipy's Simpson rule, independently of the code's own quadratures.
* No friction: the growth law work(u) = slope u + intercept against the work of several
  periods of one long run (Simpson of the power column) started from rest.
* Coulomb floor: the work balance with the skidding dissipation, and the speed law's own
  terminal speed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import simpson

import rollerracer as rr
from rollerracer.analysis.energy import (
    energy_units,
    floor_energy,
    per_period_energy,
    period_start_indices,
)
from rollerracer.analysis.summary import analyze
from rollerracer.errors import InvalidParameterError

#: samples of the last period of the direct runs (Simpson's rule; max |tau| from them)
FINE = 4097


def _last_period(p, periods: int):
    """A direct ODE run of ``periods`` periods from the preset's start, sampled finely over the
    last period only."""
    T = p.control.period
    times = np.linspace((periods - 1) * T, periods * T, FINE)
    run = rr.simulate(p.simulation_params, p.control, periods * T, **p.initial, t_eval=times,
                      engine="ode", rtol=1e-11, atol=1e-13)  # fmt: skip
    return run, T


def _quadratures(run, T):
    t, tau, power = run.t, run["torque"], run["power"]
    return {
        "work": simpson(power, x=t),
        "positive_work": simpson(np.maximum(power, 0.0), x=t),
        "rms_torque": math.sqrt(simpson(tau**2, x=t) / T),
        "peak_torque": float(np.max(np.abs(tau))),
        "mean_v1": simpson(run.v1, x=t) / T,
        "dissipated": float(run["dissipated"][-1] - run["dissipated"][0]),
    }


def _toy_viscous():
    # the toy racer with weakly viscous wheels: k1 = k2 = 4, Floquet multiplier about 0.52
    return rr.preset("toy").with_overrides({"kappa1": 0.01, "kappa2": 0.01})


@pytest.mark.parametrize(("preset", "periods"), [("fig9", 80), ("fig10a", 80), ("toy", 60)])
def test_attractor_energy_matches_the_last_period_of_a_long_run(preset, periods):
    p = _toy_viscous() if preset == "toy" else rr.preset(preset)
    result = analyze(p.params, p.control, p.t_end, **p.initial)
    assert result.regime == "viscous"
    # the transient must be over long before the last period starts
    assert result.floquet_multiplier ** (periods - 1) < 1e-9
    e = result.energy
    assert e["operating_point"] == "attractor"
    run, T = _last_period(p, periods)
    q = _quadratures(run, T)
    # Simpson on 4097 smooth samples: ~1e-12; the kinked max(P, 0): ~1e-7 relative
    assert e["work"] == pytest.approx(q["work"], rel=1e-7)
    assert e["mean_power"] == pytest.approx(q["work"] / T, rel=1e-7)
    assert e["dissipated"] == pytest.approx(q["dissipated"], rel=1e-7)
    assert e["rms_torque"] == pytest.approx(q["rms_torque"], rel=1e-6)
    # the operating point's peak is read from 1025 samples: below the true peak by O(h^2)
    assert e["peak_torque"] == pytest.approx(q["peak_torque"], rel=2e-5)
    assert e["positive_work"] == pytest.approx(q["positive_work"], rel=1e-5)
    # the speed of the operating point is the attractor's mean speed (the period map's mean)
    assert e["mean_v1"] == pytest.approx(q["mean_v1"], rel=1e-8)
    assert e["mean_v1"] == pytest.approx(result.v1_mean, rel=1e-8)


def test_frictionless_growth_law_matches_a_long_run():
    """toy (SI, no friction): the work of period k of a run from rest equals
    slope v1(kT) + intercept, and v1(kT) grows by the speed gain of Proposition 1."""
    p = rr.preset("toy")
    result = analyze(p.params, p.control, p.t_end, **p.initial)
    e = result.energy
    assert e["operating_point"].startswith("none (the frictionless racer speeds up")
    T, per, periods = p.control.period, 512, 30
    times = np.linspace(0.0, periods * T, periods * per + 1)
    run = rr.simulate(p.simulation_params, p.control, periods * T, **p.initial, t_eval=times,
                      engine="ode", rtol=1e-11, atol=1e-13)  # fmt: skip
    for k in (0, 9, 29):
        s = slice(k * per, (k + 1) * per + 1)
        work = simpson(run["power"][s], x=run.t[s])
        u = run.v1[k * per]
        assert u == pytest.approx(k * result.speed_gain_per_period, abs=1e-9)
        law = e["work_per_period_slope"] * u + e["work_per_period_intercept"]
        assert work == pytest.approx(law, rel=1e-7)
    # the first period from rest is the intercept
    assert e["work"] == pytest.approx(e["work_per_period_intercept"], rel=1e-9)


def test_per_period_energy_approaches_the_operating_point():
    """fig9 from rest: the per-period arrays of one run end at the attractor's numbers."""
    p = rr.preset("fig9")
    T, per, periods = p.control.period, 1024, 60
    run = rr.simulate(p.params, p.control, periods * T, **p.initial,
                      t_eval=np.linspace(0.0, periods * T, periods * per + 1),
                      engine="ode", rtol=1e-11, atol=1e-13)  # fmt: skip
    arrays = per_period_energy(run)
    assert arrays["t_start"] == pytest.approx(np.arange(periods) * T)
    e = analyze(p.params, p.control, p.t_end, **p.initial).energy
    for key in ("mean_v1", "rms_torque", "mean_power", "work"):
        assert arrays[key][-1] == pytest.approx(e[key], rel=1e-6), key
    assert arrays["peak_torque"][-1] == pytest.approx(e["peak_torque"], rel=1e-5)
    # the first period is the one from rest: far from the attractor
    assert arrays["mean_v1"][0] < 0.7 * e["mean_v1"]
    # a window: only the complete periods inside it
    part = per_period_energy(run, t_range=(2.5 * T, 7.0 * T))
    assert part["t_start"] == pytest.approx(np.arange(3, 7) * T)
    assert part["work"] == pytest.approx(arrays["work"][3:7])


def test_period_starts_must_be_samples():
    t = np.linspace(0.0, 3.0, 31)
    assert list(period_start_indices(t, 1.0)) == [0, 10, 20, 30]
    with pytest.raises(InvalidParameterError, match="t = 1 is not a sample"):
        period_start_indices(np.linspace(0.0, 3.0, 29), 1.0)
    with pytest.raises(InvalidParameterError, match=r"no complete period.*T = 2"):
        period_start_indices(t, 2.0, (0.5, 2.5))


def test_units():
    assert energy_units(True) == {"torque": "N m", "power": "W", "work": "J", "speed": "m/s",
                                  "time": "s"}  # fmt: skip
    assert set(energy_units(False).values()) == {"1"}


def test_floor_energy_at_the_terminal_speed():
    """toy on mu = 0.3: the last period of the stick/slip run is at the terminal speed, and
    its hinge work is all dissipated by skidding (no viscous friction, T periodic)."""
    p = rr.preset("toy")
    from rollerracer.friction import Coulomb

    floor = Coulomb(0.3, gravity=9.81)
    e = floor_energy(p.simulation_params, p.control, floor, periods=60)
    law = e["speed_law"]
    assert law["kind"] == "terminal"
    assert e["operating_point"] == "terminal speed on a Coulomb floor mu=0.3"
    # the speed law's terminal speed is the period mean of v1 over that same period
    assert e["mean_v1"] == pytest.approx(law["terminal_speed"], rel=1e-12)
    assert e["dissipated"] == 0.0
    assert e["kinetic_energy_gain"] == pytest.approx(0.0, abs=1e-6 * e["work"])
    assert e["skid_dissipated"] == pytest.approx(e["work"], rel=1e-6)
    assert e["work"] > 0 and e["peak_torque"] >= e["rms_torque"] > 0
    # the same through analyze(floor=...)
    again = analyze(p.simulation_params, p.control, p.t_end, **p.initial, floor=floor,
                    floor_periods=60).energy  # fmt: skip
    assert again["work"] == e["work"] and again["operating_point"] == e["operating_point"]


def test_floor_needs_physical_parameters():
    from rollerracer.friction import Coulomb

    p = rr.preset("fig9")
    with pytest.raises(InvalidParameterError, match="PhysicalParams"):
        analyze(p.params, p.control, 10.0, floor=Coulomb(0.3, gravity=9.81))
