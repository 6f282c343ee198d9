"""ReducedParams and PhysicalParams: validation, conversion, immutability."""

from __future__ import annotations

import dataclasses
import math

import pytest

from rollerracer import (
    ConfigError,
    InvalidParameterError,
    PhysicalParams,
    ReducedParams,
    RollerRacerError,
)

BASE = dict(J1=30, J2=3, M=3, c1=2, c2=1, delta=2, eps=1)


def test_values_are_coerced_to_float_and_defaults_are_frictionless():
    p = ReducedParams(**BASE)
    assert all(type(v) is float for v in p.as_dict().values())
    assert (p.k1, p.k2, p.b1, p.b2) == (0.0, 0.0, 0.0, 0.0)
    assert not p.has_friction
    assert p.replace(k2=0.1).has_friction
    assert p.as_dict() == {**{k: float(v) for k, v in BASE.items()}, "k1": 0.0, "k2": 0.0,
                           "b1": 0.0, "b2": 0.0}  # fmt: skip


@pytest.mark.parametrize(
    ("key", "value", "quoted"),
    [
        ("M", 0, "M must be > 0, got 0.0"),
        ("M", -1, "M must be > 0, got -1.0"),
        ("J1", 0.0, "J1 must be > 0, got 0.0"),
        ("J1", -2.5, "J1 must be > 0, got -2.5"),
        ("k1", -0.1, "k1 must be >= 0, got -0.1"),
        ("k2", -1e-3, "k2 must be >= 0, got -0.001"),
        ("J2", math.nan, "J2 must be finite, got nan"),
        ("delta", math.inf, "delta must be finite, got inf"),
        ("eps", -math.inf, "eps must be finite, got -inf"),
        ("c1", "abc", "c1 must be a real number, got 'abc'"),
        ("c2", None, "c2 must be a real number, got None"),
        ("M", True, "M must be a real number, got True"),
    ],
)
def test_invalid_reduced_params_quote_the_value(key, value, quoted):
    with pytest.raises(InvalidParameterError) as info:
        ReducedParams(**{**BASE, key: value})
    assert str(info.value) == quoted
    assert isinstance(info.value, RollerRacerError)
    assert isinstance(info.value, ValueError)


def test_frozen():
    p = ReducedParams(**BASE)
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.M = 5.0  # type: ignore[misc]


def test_replace_validates_and_rejects_unknown_keys():
    p = ReducedParams(**BASE)
    assert p.replace(M=4).M == 4.0 and p.M == 3.0
    with pytest.raises(InvalidParameterError, match="M must be > 0, got -1.0"):
        p.replace(M=-1)
    with pytest.raises(ConfigError, match=r"'m'.*allowed keys: J1, J2, M, c1, c2, delta, eps"):
        p.replace(m=1)


def test_from_mapping():
    assert ReducedParams.from_mapping(BASE) == ReducedParams(**BASE)
    with pytest.raises(ConfigError) as info:
        ReducedParams.from_mapping({**BASE, "J3": 1})
    assert "'J3'" in str(info.value) and "k1, k2, b1, b2" in str(info.value)
    with pytest.raises(ConfigError, match="missing parameter key.*'delta'"):
        ReducedParams.from_mapping({k: v for k, v in BASE.items() if k != "delta"})


# Hand computation (every step exact or nearly so in decimal):
#   m1 = 2, m2 = 3, a1 = 0.5, a2 = 0.25, c1 = 1.5, c2 = 1, I1 = 0.7, I2 = 0.4,
#   h1 = 0.5, h2 = 0.25, kappa1 = 0.2, kappa2 = 0.1, b1 = 0.3, b2 = 0.4
#   J1 = I1 + I2 + m1 a1^2 + m2 (a2^2 + c1^2 - c2^2) = 1.1 + 0.5 + 3 (0.0625 + 2.25 - 1) = 5.5375
#   J2 = I2 + m2 (a2^2 - c2^2) = 0.4 + 3 (0.0625 - 1) = -2.4125
#   M = 5;  delta = c1 a2 m2 - c2 a1 m1 = 1.125 - 1 = 0.125;  eps = m1 a1 - c1 m2 = 1 - 4.5 = -3.5
#   k1 = 0.2 / 0.25 = 0.8;  k2 = 0.1 / 0.0625 = 1.6
#   about the hinge: I1 + m1 (c1 + a1)^2 = 0.7 + 2 * 4 = 8.7;
#                    I2 + m2 (c2 - a2)^2 = 0.4 + 3 * 0.5625 = 2.0875
PHYS = dict(m1=2, m2=3, a1=0.5, a2=0.25, c1=1.5, c2=1, I1=0.7, I2=0.4, b1=0.3, b2=0.4,
            h1=0.5, h2=0.25, kappa1=0.2, kappa2=0.1)  # fmt: skip


def test_physical_reduced_against_hand_values():
    phys = PhysicalParams(**PHYS)
    r = phys.reduced()
    expected = dict(J1=5.5375, J2=-2.4125, M=5, c1=1.5, c2=1, delta=0.125, eps=-3.5,
                    k1=0.8, k2=1.6, b1=0.3, b2=0.4)  # fmt: skip
    for key, value in expected.items():
        assert getattr(r, key) == pytest.approx(value, rel=1e-14, abs=1e-15), key
    assert phys.moment_about_hinge_1 == pytest.approx(8.7, rel=1e-14)
    assert phys.moment_about_hinge_2 == pytest.approx(2.0875, rel=1e-14)


def test_physical_without_wheel_radii_has_no_friction():
    phys = PhysicalParams(**{**PHYS, "h1": None, "h2": None, "kappa1": 0, "kappa2": 0})
    assert not phys.reduced().has_friction
    assert phys.h1 is None


@pytest.mark.parametrize(
    ("key", "value", "quoted"),
    [
        ("m1", 0, "m1 must be > 0, got 0.0"),
        ("m2", -3, "m2 must be > 0, got -3.0"),
        ("I1", 0, "I1 must be > 0, got 0.0"),
        ("I2", -0.5, "I2 must be > 0, got -0.5"),
        ("h1", 0, "h1 must be > 0, got 0.0"),
        ("h2", -1, "h2 must be > 0, got -1.0"),
        ("kappa2", -0.1, "kappa2 must be >= 0, got -0.1"),
        ("b1", -1, "b1 must be >= 0, got -1.0"),
        ("a1", math.nan, "a1 must be finite, got nan"),
    ],
)
def test_invalid_physical_params_quote_the_value(key, value, quoted):
    with pytest.raises(InvalidParameterError) as info:
        PhysicalParams(**{**PHYS, key: value})
    assert str(info.value) == quoted


def test_friction_needs_wheel_radius():
    with pytest.raises(InvalidParameterError, match=r"kappa1 = 0.2 > 0 needs the wheel radius h1"):
        PhysicalParams(**{**PHYS, "h1": None})


def test_reduced_with_non_positive_j1_is_rejected():
    # c2 large against c1: J1 = 0.02 + 0.02 + 0 + 1 * (0 + 0 - 4) = -3.96 < 0
    phys = PhysicalParams(m1=1, m2=1, a1=0, a2=0, c1=0, c2=2, I1=0.02, I2=0.02)
    with pytest.raises(InvalidParameterError, match="J1 must be > 0, got -3.96"):
        phys.reduced()


def test_physical_from_mapping_rejects_unknown_keys():
    assert PhysicalParams.from_mapping(PHYS) == PhysicalParams(**PHYS)
    with pytest.raises(ConfigError, match="'mass'.*allowed keys: m1, m2"):
        PhysicalParams.from_mapping({**PHYS, "mass": 1})
