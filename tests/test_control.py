"""Harmonic and Fourier controls: values, derivatives, periods, validation, mappings."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rollerracer import ConfigError, Control, Fourier, Harmonic, InvalidParameterError
from rollerracer.control import control_from_mapping


def test_harmonic_exact_values():
    c = Harmonic(alpha=0.5, Omega=2.0, beta=0.25)
    assert c.phi(0.0) == 0.25
    assert c.dphi(0.0) == pytest.approx(1.0)  # alpha Omega
    assert c.ddphi(0.0) == 0.0
    quarter = math.pi / 4  # Omega t = pi/2
    assert c.phi(quarter) == pytest.approx(0.75)
    assert c.dphi(quarter) == pytest.approx(0.0, abs=1e-15)
    assert c.ddphi(quarter) == pytest.approx(-2.0)  # -alpha Omega^2
    assert c.period == pytest.approx(math.pi)


def _central_differences(f, t, h=1e-5):
    return (f(t + h) - f(t - h)) / (2 * h)


CONTROLS = [
    Harmonic(alpha=1 / 3, Omega=1.0),
    Harmonic(alpha=1.5, Omega=2.5, beta=math.pi / 2),
    Fourier(Omega=1.3, a0=0.2, cos=(0.3, -0.1, 0.05), sin=(0.4, 0.0, 0.0, 0.02)),
    Fourier(Omega=0.7, cos=(0.5,)),
]


@pytest.mark.parametrize("control", CONTROLS, ids=repr)
def test_derivatives_match_finite_differences(control):
    t = np.linspace(-3.0, 17.0, 401)
    np.testing.assert_allclose(_central_differences(control.phi, t), control.dphi(t), atol=1e-8)
    np.testing.assert_allclose(_central_differences(control.dphi, t), control.ddphi(t), atol=1e-8)


@pytest.mark.parametrize("control", CONTROLS, ids=repr)
def test_period(control):
    t = np.linspace(0.0, 10.0, 57)
    for f in (control.phi, control.dphi, control.ddphi):
        np.testing.assert_allclose(f(t + control.period), f(t), atol=1e-12)
    # and no shorter period of the fundamental: half a period changes phi (first harmonic present)
    assert not np.allclose(control.phi(t + control.period / 2), control.phi(t))


def test_fourier_with_one_sine_term_equals_harmonic():
    h = Harmonic(alpha=0.7, Omega=1.9, beta=-0.3)
    f = Fourier(Omega=1.9, a0=-0.3, sin=(0.7,))
    t = np.linspace(0, 20, 301)
    for name in ("phi", "dphi", "ddphi"):
        np.testing.assert_allclose(getattr(f, name)(t), getattr(h, name)(t), rtol=1e-13, atol=1e-14)
    assert f.period == h.period


def test_fourier_higher_harmonic_exact():
    # phi = 0.1 cos(2 Omega t): phi' = -0.2 Omega sin(2 Omega t),
    # phi'' = -0.4 Omega^2 cos(2 Omega t)
    f = Fourier(Omega=3.0, cos=(0.0, 0.1))
    t = np.array([0.0, 0.1, 1.0])
    np.testing.assert_allclose(f.phi(t), 0.1 * np.cos(6 * t), rtol=1e-14)
    np.testing.assert_allclose(f.dphi(t), -0.6 * np.sin(6 * t), rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(f.ddphi(t), -3.6 * np.cos(6 * t), rtol=1e-14)


@pytest.mark.parametrize("control", CONTROLS, ids=repr)
def test_vectorised_shapes(control):
    t = np.linspace(0, 1, 6).reshape(2, 3)
    for f in (control.phi, control.dphi, control.ddphi):
        assert f(t).shape == (2, 3)
        assert np.ndim(f(0.5)) == 0
        assert f(t)[1, 2] == pytest.approx(float(f(1.0)))


def test_empty_fourier_is_constant():
    f = Fourier(Omega=1.0, a0=0.4)
    t = np.linspace(0, 5, 4)
    np.testing.assert_array_equal(f.phi(t), np.full(4, 0.4))
    np.testing.assert_array_equal(f.dphi(t), np.zeros(4))


@settings(max_examples=40, deadline=None)
@given(
    omega=st.floats(0.2, 3.0),
    a0=st.floats(-1, 1),
    cos=st.lists(st.floats(-1, 1), max_size=4),
    sin=st.lists(st.floats(-1, 1), max_size=4),
    t=st.floats(-20, 20),
)
def test_fourier_derivatives_property(omega, a0, cos, sin, t):
    f = Fourier(Omega=omega, a0=a0, cos=cos, sin=sin)
    h = 1e-5
    scale = 1 + sum(abs(c) for c in (*cos, *sin)) * (4 * omega) ** 3
    assert float(f.dphi(t)) == pytest.approx(
        float((f.phi(t + h) - f.phi(t - h)) / (2 * h)), abs=1e-7 * scale
    )
    assert float(f.ddphi(t)) == pytest.approx(
        float((f.dphi(t + h) - f.dphi(t - h)) / (2 * h)), abs=1e-7 * scale
    )


@pytest.mark.parametrize(
    ("make", "quoted"),
    [
        (lambda: Harmonic(alpha=1, Omega=0), "Omega must be > 0, got 0.0"),
        (lambda: Harmonic(alpha=1, Omega=-2), "Omega must be > 0, got -2.0"),
        (lambda: Harmonic(alpha=1, Omega=math.nan), "Omega must be finite, got nan"),
        (lambda: Harmonic(alpha=math.inf, Omega=1), "alpha must be finite, got inf"),
        (lambda: Harmonic(alpha=1, Omega=1, beta=math.nan), "beta must be finite, got nan"),
        (lambda: Fourier(Omega=0), "Omega must be > 0, got 0.0"),
        (lambda: Fourier(Omega=1, a0=math.inf), "a0 must be finite, got inf"),
        (lambda: Fourier(Omega=1, cos=(0.1, math.nan)), "cos[1] must be finite, got nan"),
        (lambda: Fourier(Omega=1, sin="0.1"), "sin must be a sequence of numbers, got '0.1'"),
    ],
)
def test_invalid_controls_quote_the_value(make, quoted):
    with pytest.raises(InvalidParameterError) as info:
        make()
    assert str(info.value) == quoted


def test_coefficients_are_tuples_of_floats():
    f = Fourier(Omega=1, cos=[1, 2], sin=np.array([0.5]))
    assert f.cos == (1.0, 2.0) and f.sin == (0.5,)
    assert all(type(c) is float for c in (*f.cos, *f.sin))


def test_as_dict_round_trip_and_protocol():
    for control in CONTROLS:
        assert isinstance(control, Control)
        d = control.as_dict()
        assert d["kind"] in ("harmonic", "fourier")
        assert control_from_mapping(d) == control


def test_control_from_mapping_defaults_and_errors():
    assert control_from_mapping({"alpha": 0.5, "Omega": 2}) == Harmonic(0.5, 2.0, 0.0)
    with pytest.raises(ConfigError) as info:
        control_from_mapping({"kind": "harmonic", "alpha": 1, "Omega": 1, "omega": 2})
    assert "'omega'" in str(info.value) and "allowed keys: kind, alpha, Omega, beta" in str(
        info.value
    )
    with pytest.raises(ConfigError, match="allowed keys: kind, Omega, a0, cos, sin"):
        control_from_mapping({"kind": "fourier", "Omega": 1, "alpha": 1})
    with pytest.raises(ConfigError, match="unknown control kind 'square'; allowed kinds"):
        control_from_mapping({"kind": "square", "Omega": 1})
    with pytest.raises(ConfigError, match="missing key.*'Omega'"):
        control_from_mapping({"kind": "harmonic", "alpha": 1})
    with pytest.raises(InvalidParameterError, match="Omega must be > 0, got -1.0"):
        control_from_mapping({"kind": "fourier", "Omega": -1})
