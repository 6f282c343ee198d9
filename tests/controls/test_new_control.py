"""A new control, written in this file alone, works through every consumer of a control.

``SmoothSquare`` is a periodic hinge angle without a finite Fourier series: it registers its
kind and gives its exact range, nothing else. ``simulate`` (ode and periodic engines),
``analyze``, a sweep, the explorer's problem and the TOML round trip take it as they take the
paper's harmonic gait.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.integrate import trapezoid

import rollerracer as rr
from rollerracer._validate import finite_float, positive
from rollerracer.controls import PeriodicControl, control_from_mapping, register_control
from rollerracer.scenario import Scenario


@register_control
@dataclass(frozen=True)
class SmoothSquare(PeriodicControl):
    """φ(t) = alpha tanh(k sin Ωt) / tanh(k) + beta: a square wave with rounded edges."""

    kind = "smooth_square"

    alpha: float
    Omega: float
    k: float = 3.0
    beta: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "alpha", finite_float("alpha", self.alpha))
        object.__setattr__(self, "Omega", positive("Omega", self.Omega))
        object.__setattr__(self, "k", positive("k", self.k))
        object.__setattr__(self, "beta", finite_float("beta", self.beta))

    @property
    def period(self) -> float:
        return 2 * math.pi / self.Omega

    def _u(self, t):
        return self.k * np.sin(self.Omega * np.asarray(t, dtype=float))

    def phi(self, t):
        return self.alpha * np.tanh(self._u(t)) / math.tanh(self.k) + self.beta

    def dphi(self, t):
        c = self.k * self.Omega * np.cos(self.Omega * np.asarray(t, dtype=float))
        return self.alpha / math.tanh(self.k) * c / np.cosh(self._u(t)) ** 2

    def ddphi(self, t):
        t = np.asarray(t, dtype=float)
        u, w = self._u(t), self.Omega
        du = self.k * w * np.cos(w * t)
        ddu = -self.k * w**2 * np.sin(w * t)
        sech2 = 1 / np.cosh(u) ** 2
        return self.alpha / math.tanh(self.k) * (ddu * sech2 - 2 * du**2 * sech2 * np.tanh(u))

    @property
    def centre(self) -> float:
        return self.beta

    def exact_range(self):
        return self.beta, -abs(self.alpha), abs(self.alpha)


GAIT = SmoothSquare(alpha=0.3, Omega=1.0, beta=math.pi / 2)
TABLE = {"kind": "smooth_square", "alpha": 0.3, "Omega": 1.0, "k": 3.0, "beta": math.pi / 2}


def _scenario(t_end=60.0):
    return rr.preset("fig9").scenario.replace(control=GAIT, t_end=t_end)


def test_its_table_and_the_toml_round_trip():
    assert control_from_mapping(TABLE) == GAIT
    scenario = _scenario()
    assert Scenario.loads(scenario.dumps()) == scenario
    assert scenario.with_overrides({"k": 5.0}).control == SmoothSquare(0.3, 1.0, 5.0, math.pi / 2)


def test_simulate_with_two_engines_that_agree():
    ode = rr.simulate(_scenario(), engine="ode", rtol=1e-11, atol=1e-12, samples=61)
    periodic = rr.simulate(_scenario(), engine="periodic", samples=61)
    assert np.allclose(ode.v1, periodic.v1, atol=1e-8)
    assert np.allclose(ode.x, periodic.x, atol=1e-6)


def test_analyze_takes_it():
    result = rr.analyze(_scenario())
    # the mean speed over the last period of a long direct run (on the attractor by then:
    # the Floquet multiplier is about 0.75 a period), by the trapezoid rule on 2001 samples
    t = np.linspace(400.0 - GAIT.period, 400.0, 2001)
    ode = rr.simulate(_scenario(t_end=400.0), engine="ode", rtol=1e-11, atol=1e-12, t_eval=t)
    mean = trapezoid(ode.v1, ode.t) / GAIT.period
    assert result.regime == "viscous" and result.v1_mean == pytest.approx(mean, rel=1e-6)


def test_a_sweep_takes_it(tmp_path):
    pytest.importorskip("dask")
    from rollerracer.studies import loads_study, open_study, run_study

    (tmp_path / "base.toml").write_text(_scenario().dumps(), encoding="utf-8")
    study = loads_study('base = "base.toml"\nquantities = ["v1_mean"]\n'
                        "[axes]\nk = [1.0, 4.0]\n", folder=tmp_path)  # fmt: skip
    run_study(study, tmp_path / "s.zarr", serial=True, progress=False)
    ds = open_study(tmp_path / "s.zarr")
    assert ds["error"].values.tolist() == [0, 0]
    for k, value in zip([1.0, 4.0], ds["v1_mean"].values, strict=True):
        direct = rr.analyze(_scenario().with_overrides({"k": k})).v1_mean
        assert value == pytest.approx(direct, rel=1e-9)


def test_the_explorer_problem_takes_it():
    from rollerracer.explorer.problem import Inputs, build_problem

    p = rr.preset("fig9")
    inputs = Inputs(preset="fig9", params=p.params.as_dict(), control=TABLE,
                    initial=dict(p.initial), t_end=30.0)  # fmt: skip
    assert build_problem(inputs).control == GAIT
