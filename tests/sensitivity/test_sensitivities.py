"""Forward sensitivities of a run against differences of runs (issue 21).

Every reference is a Richardson-extrapolated central difference of independent runs of the
``ode`` engine at rtol = 1e-12 (no sensitivities integrated): with D(h) = (X(p + h) -
X(p - h)) / 2h, the reference (4 D(h/2) - D(h)) / 3 has a truncation error O(h^4), and the
runs' own error of about 1e-12 is divided by h = 1e-3 |p| (1e-3 for p = 0).  The error
is measured relative to the largest |reference| of the column, or absolutely where that is
below 1 (a vanishing derivative, e.g. d(v1)/d(y_0) = 0).  The perturbed runs change the
parameter through the scenario (``with_overrides`` or a replaced control), so they share no
code with the variational equations.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.controls import Fourier, Harmonic
from rollerracer.errors import RollerRacerError

COLUMNS = ("v1", "psi", "x", "y", "omega", "v2")
RTOL = 1e-12
SAMPLES = 101


def _run(scenario, **kw):
    return rr.simulate(scenario, engine="ode", rtol=RTOL, atol=1e-14, samples=SAMPLES, **kw)


def _value(scenario, name):
    """The current value of a flat key of the scenario."""
    if name.endswith("_0"):
        return getattr(scenario.state, name[:-2])
    if hasattr(scenario.control, name):
        return getattr(scenario.control, name)
    return getattr(scenario.vehicle, name)


def _richardson(make, value, h):
    """(4 D(h/2) - D(h)) / 3 for every column, D the central difference of ``make(p)``."""
    def central(step):
        plus, minus = _run(make(value + step)), _run(make(value - step))
        return {c: (plus[c] - minus[c]) / (2 * step) for c in COLUMNS}

    coarse, fine = central(h), central(h / 2)
    return {c: (4 * fine[c] - coarse[c]) / 3 for c in COLUMNS}


def _check(scenario, names, makers=None):
    run = _run(scenario, sensitivities=list(names))
    for name in names:
        if makers and name in makers:
            make, value = makers[name]
        else:
            value = _value(scenario, name)
            make = lambda v, name=name: scenario.with_overrides({name: v})  # noqa: E731
        h = 1e-3 * abs(value) if value else 1e-3
        reference = _richardson(make, value, h)
        for column in COLUMNS:
            exact = run.sensitivity(column, name)
            scale = max(np.max(np.abs(reference[column])), 1.0)
            error = np.max(np.abs(exact - reference[column])) / scale
            assert error < 1e-7, (name, column, error)


def test_fig9_viscous_body_control_and_initial_parameters():
    s = rr.preset("fig9").scenario.with_overrides({"t_end": 20.0})
    _check(s, ["k1", "J1", "delta", "c1", "alpha", "Omega", "beta", "v1_0", "psi_0"])


def test_fig9_fourier_coefficients():
    s = rr.preset("fig9").scenario.with_overrides({"t_end": 15.0})
    gait = Fourier(Omega=1.0, a0=1.5, cos=(0.1,), sin=(0.3, 0.05))

    def coefficient(field, i):
        def make(v):
            values = list(getattr(gait, field))
            values[i] = v
            return s.replace(control=dataclasses.replace(gait, **{field: tuple(values)}))
        return make, getattr(gait, field)[i]

    makers = {"cos[0]": coefficient("cos", 0), "sin[1]": coefficient("sin", 1),
              "a0": (lambda v: s.replace(control=dataclasses.replace(gait, a0=v)), gait.a0),
              "Omega": (lambda v: s.replace(control=dataclasses.replace(gait, Omega=v)), 1.0)}
    _check(s.replace(control=gait), list(makers), makers)


def test_fig5_frictionless():
    s = rr.preset("fig5").scenario.with_overrides({"t_end": 10.0})
    _check(s, ["c2", "eps", "J2", "M", "delta", "alpha", "beta", "v1_0", "y_0"])


def test_toy_physical_parameters():
    # toy's own kappa = 0 lies on the bound kappa >= 0: a toy with friction
    s = rr.preset("toy").scenario.with_overrides({"kappa1": 0.02, "kappa2": 0.01,
                                                  "t_end": 5.0})
    _check(s, ["m1", "m2", "a1", "a2", "c1", "I1", "I2", "h1", "kappa1", "kappa2", "Omega",
               "v1_0"])


def test_initial_sensitivities_of_a_still_start_are_units():
    # dX(0)/dX_0 is the identity and no parameter moves the initial state
    run = rr.simulate(rr.preset("fig9").scenario.with_overrides({"t_end": 1.0}),
                      sensitivities=["x_0", "y_0", "k1"], samples=11)
    assert run.sensitivity("x", "x_0")[0] == 1.0 and run.sensitivity("y", "x_0")[0] == 0.0
    assert run.sensitivity("x", "k1")[0] == 0.0
    # a shift of the start moves the whole path rigidly: d(x)/d(x_0) = 1 at every sample
    np.testing.assert_allclose(run.sensitivity("x", "x_0"), 1.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(run.sensitivity("v1", "y_0"), 0.0, rtol=0, atol=1e-12)


def test_input_derivatives_of_the_gaits():
    # against central differences of phi, phi', phi'' of the perturbed gait (error O(h^2))
    t = np.linspace(0.0, 7.0, 23)
    h = 1e-5
    gaits = {
        Harmonic(0.4, 1.7, 0.2): {"alpha": "alpha", "Omega": "Omega", "beta": "beta"},
        Fourier(2.0, 0.1, (0.3, -0.2), (0.1,)): {"Omega": "Omega", "a0": "a0"},
    }
    for gait, fields in gaits.items():
        exact = gait.input_derivatives(t, tuple(fields))
        for row, field in enumerate(fields.values()):
            v = getattr(gait, field)
            plus = dataclasses.replace(gait, **{field: v + h})
            minus = dataclasses.replace(gait, **{field: v - h})
            for k, f in enumerate(("phi", "dphi", "ddphi")):
                fd = (getattr(plus, f)(t) - getattr(minus, f)(t)) / (2 * h)
                np.testing.assert_allclose(exact[row, k], fd, rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize("kwargs, match", [
    ({"engine": "periodic"}, "'ode' engine only"),
    ({"sensitivities": ["nope"]}, "nope"),
    ({"sensitivities": "k1"}, "sequence of parameter names"),
    ({"sensitivities": ["k1", "k1"]}, "twice"),
])
def test_refusals(kwargs, match):
    s = rr.preset("fig9").scenario.with_overrides({"t_end": 1.0})
    kwargs = {"sensitivities": ["k1"], **kwargs}
    with pytest.raises(RollerRacerError, match=match):
        rr.simulate(s, samples=3, **kwargs)


def test_refuses_a_later_start_and_names_a_missing_sensitivity():
    s = rr.preset("fig9").scenario.with_overrides({"t_end": 2.0})
    with pytest.raises(RollerRacerError, match="t0 = 1.0"):
        rr.simulate(s.replace(t0=1.0), sensitivities=["k1"], samples=3)
    run = rr.simulate(s, sensitivities=["k1"], samples=3)
    with pytest.raises(KeyError, match="by the parameters k1"):
        run.sensitivity("x", "alpha")
    assert rr.simulate(s, samples=3).sensitivities == {}


def test_fig5_speed_gain_per_period_against_proposition_1():
    # The speed gain per period of a frictionless run, v1(T) - v1(0) = -k T (Proposition 1,
    # rollerracer.analysis.frictionless: the closed form of P and the spectral period map, no
    # ODE), differentiated by Richardson differences of that closed form; the run's exact
    # d v1(T)/dp is the same derivative (S(0) = 0 for a body or gait parameter).
    from rollerracer.analysis.frictionless import frictionless

    s = rr.preset("fig5").scenario
    period = s.control.period
    run = rr.simulate(s.with_overrides({"t_end": period}), engine="ode", rtol=1e-12,
                      atol=1e-14, samples=3, sensitivities=["alpha", "eps", "c2"])
    for name in ("alpha", "eps", "c2"):
        value = _value(s, name)

        def gain(v, name=name):
            changed = s.with_overrides({name: v})
            return frictionless(changed.params, changed.control).speed_gain_per_period

        h = 1e-3 * abs(value)
        d = [(gain(value + e) - gain(value - e)) / (2 * e) for e in (h, h / 2)]
        reference = (4 * d[1] - d[0]) / 3
        assert run.sensitivity("v1", name)[-1] == pytest.approx(reference, rel=1e-7), name
