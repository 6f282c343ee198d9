"""The preset toy_rolling: toy with rolling resistance, its gait settling near 1 m/s."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.analysis.viscous import viscous


def test_toy_rolling_is_toy_with_rolling_resistance():
    toy, rolling = rr.preset("toy").scenario, rr.preset("toy_rolling").scenario
    assert rolling.physical.kappa1 == rolling.physical.kappa2 > 0
    bare = dataclasses.replace(rolling.physical, kappa1=0.0, kappa2=0.0)
    assert bare == toy.physical and rolling.control == toy.control
    assert rolling.params.has_friction


def test_the_gait_settles_near_one_metre_per_second_on_the_full_model():
    """Independent of the attractor formula: integrate the full model (ode engine) long enough
    that the transient is gone (multiplier ~0.947 a period: 0.947^150 < 3e-4) and average v1
    over the last whole periods."""
    s = rr.preset("toy_rolling").scenario
    T = s.control.period
    t = np.linspace(150 * T, 155 * T, 2001)
    run = rr.simulate(s.with_overrides({"t_end": 155 * T}), engine="ode", t_eval=t)
    mean = np.trapezoid(run["v1"], run["t"]) / (run["t"][-1] - run["t"][0])
    assert mean == pytest.approx(1.0, abs=0.01)
    # and the attractor's mean speed of Proposition 2 agrees with it
    assert viscous(s.params, s.control).v1_mean == pytest.approx(mean, rel=1e-3)
