"""Gait primitives against the full model: one route is the exact period map and the closed
form of a coast, the other the ode engine's integration of the same motion."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.controls import Hold
from rollerracer.model.model import Model
from rollerracer.planning.primitives import coast, coast_decay, gait_primitive


@pytest.fixture(scope="module")
def rolling():
    return rr.preset("toy_rolling").scenario


def _ode_end(scenario, control, t_end, **initial):
    run = rr.simulate(scenario.replace(control=control, t_end=t_end).with_overrides(initial),
                      engine="ode", samples=int(t_end) + 1)
    return run


def test_whole_periods_of_a_gait_agree_with_the_ode_engine(rolling):
    model = Model(rolling.params)
    prim = gait_primitive(model, 0.4, -0.25, 2 * math.pi)
    z, psi, u = prim.advance(0.1 + 0.2j, 0.3, 0.25, 4)
    run = _ode_end(rolling, prim.control, 4.0, v1_0=0.25, psi_0=0.3, x_0=0.1, y_0=0.2)
    np.testing.assert_allclose(z, run["x"][1:] + 1j * run["y"][1:], atol=1e-8)
    np.testing.assert_allclose(psi, run["psi"][1:], atol=1e-8)
    np.testing.assert_allclose(u, run["v1"][1:], atol=1e-8)


@pytest.mark.parametrize("angle", [0.0, 0.35, -0.7])
def test_a_coast_agrees_with_the_ode_engine(rolling, angle):
    model = Model(rolling.params)
    motion = coast(model, angle, 0.6, 9.0)
    run = _ode_end(rolling, Hold(angle), 9.0, v1_0=0.6)
    assert complex(motion.displacement) == pytest.approx(run["x"][-1] + 1j * run["y"][-1],
                                                         abs=1e-8)
    assert float(motion.rotation) == pytest.approx(run["psi"][-1], abs=1e-8)
    assert float(motion.speed) == pytest.approx(run["v1"][-1], abs=1e-9)


def test_a_frictionless_straight_coast_keeps_its_speed():
    """Exact: phi = 0, no friction: v1 constant, P moves v t straight ahead."""
    model = Model(rr.preset("toy").scenario.params)
    assert coast_decay(model, 0.0) == 0.0
    motion = coast(model, 0.0, 0.8, 2.5)
    assert complex(motion.displacement) == pytest.approx(2.0, abs=1e-15)
    assert float(motion.rotation) == 0.0 and float(motion.speed) == 0.8


def test_a_coast_on_a_circle_returns_after_a_full_turn():
    """Frictionless, hinge held at b: the heading turns by g s; after g s = 2 pi the hinge P is
    back where it started (a closed circle), whatever the speed."""
    model = Model(rr.preset("toy").scenario.params)
    p = model.params
    b = 0.5
    g = -math.sin(b) / (p.c1 * math.cos(b) + p.c2)
    motion = coast(model, b, 0.7, 2 * math.pi / abs(g) / 0.7)
    assert abs(complex(motion.displacement)) < 1e-12
    assert float(motion.rotation) == pytest.approx(-2 * math.pi, rel=1e-12)


def test_gait_primitive_of_a_singular_gait_is_refused():
    model = Model(rr.preset("toy").scenario.params)
    with pytest.raises(rr.errors.RollerRacerError):
        gait_primitive(model, 1.5, 1.0, 2 * math.pi)  # reaches S1 = 0 at cos(phi) = -1/3
