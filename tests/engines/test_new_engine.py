"""A new engine, written in this file alone, plugs into simulate like the shipped ones.

``RK4`` steps the kinematic problem with the classical fourth-order Runge-Kutta rule at a
fixed number of steps per period of the control. It is registered by name, takes its own
options and refuses others, is never chosen by ``engine="auto"`` (it states no preference),
and converges to the ODE engine's run at fourth order: an independent check of the engine
contract and of the equations the shipped engines integrate.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

import rollerracer as rr
from rollerracer._validate import integer_at_least
from rollerracer.engines import Engine, Problem, register_engine
from rollerracer.engines.columns import kinematic_trajectory
from rollerracer.model import kinematics


@register_engine
@dataclass(frozen=True)
class RK4(Engine):
    """Classical Runge-Kutta with ``steps_per_period`` steps a period (fixed step)."""

    name: ClassVar[str] = "rk4_test"
    summary: ClassVar[str] = "fixed-step classical Runge-Kutta (a test engine)"
    rtol_meaning: ClassVar[str] = "none: the step is fixed"
    steps_per_period: int = 200

    def __post_init__(self) -> None:
        integer_at_least("steps_per_period", self.steps_per_period, 4)

    def run(self, problem: Problem, times: np.ndarray):
        model, control, state = problem.model, problem.control, problem.state
        c1, c2 = model.params.c1, model.params.c2

        def rhs(t, y):
            v1, psi = y[0], y[1]
            phi, dphi, ddphi = control.phi(t), control.dphi(t), control.ddphi(t)
            omega = kinematics.omega(phi, dphi, v1, c1, c2)
            v2 = kinematics.v2(omega, c1)
            return np.array([float(model.dv1(phi, dphi, ddphi, v1)), omega,
                             v1 * np.cos(psi) - v2 * np.sin(psi),
                             v1 * np.sin(psi) + v2 * np.cos(psi)])  # fmt: skip

        h_max = control.period / self.steps_per_period
        y = np.array([state.v1, state.psi, state.x, state.y], dtype=float)
        out, t, steps = [y], 0.0, 0
        for target in times[1:]:  # whole steps between consecutive output times
            n = max(1, int(np.ceil((target - t) / h_max - 1e-12)))
            h = (target - t) / n
            for _ in range(n):
                k1 = rhs(t, y)
                k2 = rhs(t + h / 2, y + h / 2 * k1)
                k3 = rhs(t + h / 2, y + h / 2 * k2)
                k4 = rhs(t + h, y + h * k3)
                y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
                t += h
            steps += n
            out.append(y)
        stats = {"engine": self.name, "method": "RK4", "rtol": 1e-12, "atol": 0.0,
                 "nfev": 4 * steps, "steps": steps}  # fmt: skip
        return kinematic_trajectory(model, control, times, np.array(out).T, stats=stats)


SCENARIO = rr.preset("fig9").scenario.with_overrides({"t_end": 30.0})


def test_it_runs_by_name_and_converges_at_fourth_order():
    reference = rr.simulate(SCENARIO, engine="ode", rtol=1e-13, atol=1e-14, samples=31)
    errors = []
    for steps in (80, 160, 320):  # in the asymptotic range (at 40 the observed order is 3.5)
        run = rr.simulate(SCENARIO, engine="rk4_test", steps_per_period=steps, samples=31)
        assert run.engine == "rk4_test" and run.stats["steps"] >= steps * 30 / (2 * np.pi)
        errors.append(np.max(np.abs(run.x - reference.x)))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 4.0) < 0.25), orders
    assert errors[-1] < 1e-6


def test_options_are_its_own_and_auto_never_picks_it():
    with pytest.raises(rr.InvalidParameterError, match="has no option 'rtol'"):
        rr.simulate(SCENARIO, engine="rk4_test", rtol=1e-9)
    with pytest.raises(rr.InvalidParameterError, match="steps_per_period must be an integer"):
        rr.simulate(SCENARIO, engine="rk4_test", steps_per_period=2)
    assert rr.simulate(SCENARIO, samples=5).engine != "rk4_test"
    assert "rk4_test" in rr.engine_names()
