"""The ``"ode"`` engine: step the reduced equation and the reconstruction with solve_ivp.

The state is (v1, psi, x, y) and, when the wheel radii are known (``PhysicalParams`` with h1,
h2), the four wheel angles of (2.2):

    v1'  = (A - C) v1 - B + D                          (2.6)
    psi' = omega = g v1 + h                             (2.7), g, h from model.kinematics
    x'   = v1 cos psi - v2 sin psi,   y' = v1 sin psi + v2 cos psi,   v2 = -c1 omega
    h1 phi11' = b1 omega - v1,        h1 phi12' = -b1 omega - v1
    h2 phi21' = b2 (phi' + omega) - u2,  h2 phi22' = -b2 (phi' + omega) - u2

``rtol`` and ``atol`` are solve_ivp's local error tolerances on that state.

Work budget (``max_steps``): the budget of :mod:`.driver` (an estimate of the steps and
the output samples before the run, the count and its projection during it), shared with the
torque and skidding engines.  Raise ``max_steps`` to allow longer runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, Radau

from .._validate import finite_float, integer_at_least
from ..errors import IntegrationError, InvalidParameterError
from ..model import kinematics
from ..trajectory import Trajectory
from .base import Engine, Problem, register_engine
from .columns import kinematic_trajectory
from .driver import (
    DEFAULT_MAX_STEPS,
    EXPLICIT,
    StepBudget,
    estimate_steps,
    sample_dense,
    stability_steps,
)
from .sensitivity import SensitivitySystem, check_names

__all__ = ["ODE", "METHODS", "check_tolerances", "check_solver_options", "DEFAULT_MAX_STEPS",
           "minimum_steps"]

#: the solve_ivp methods accepted (scipy's step-by-step solvers of the same names)
_SOLVERS = {"DOP853": DOP853, "RK45": RK45, "RK23": RK23, "Radau": Radau, "BDF": BDF,
            "LSODA": LSODA}
METHODS = tuple(_SOLVERS)
#: horizons (in periods) beyond which ``engine="auto"`` prefers the periodic engine
AUTO_PERIODIC_AFTER = 50


def check_tolerances(rtol: float, atol: float | None = None) -> tuple[float, float | None]:
    """Validated (rtol, atol): 0 < rtol < 1 and atol > 0 (atol may be None)."""
    rtol = finite_float("rtol", rtol)
    if not 0 < rtol < 1:
        raise InvalidParameterError(f"rtol must lie in (0, 1), got {rtol!r}")
    rtol = max(rtol, 100 * float(np.finfo(float).eps))  # solve_ivp's floor (else it warns)
    if atol is not None:
        atol = finite_float("atol", atol)
        if not atol > 0:
            raise InvalidParameterError(f"atol must be > 0, got {atol!r}")
    return rtol, atol


def check_solver_options(engine: Engine, methods: tuple[str, ...] = METHODS) -> None:
    """Validate the ``method``, ``rtol`` and ``atol`` fields of a frozen solve_ivp engine and
    store the normalised tolerances on it (for its ``__post_init__``)."""
    if engine.method not in methods:
        raise InvalidParameterError(
            f"method must be one of {', '.join(methods)}, got {engine.method!r}"
        )
    rtol, atol = check_tolerances(engine.rtol, engine.atol)
    object.__setattr__(engine, "rtol", rtol)
    object.__setattr__(engine, "atol", atol)


@register_engine
@dataclass(frozen=True)
class ODE(Engine):
    """Adaptive Runge-Kutta (or implicit) integration of the full state with solve_ivp.

    Parameters
    ----------
    method
        one of :data:`METHODS` (scipy's solvers of those names).
    rtol, atol
        the solver's local error tolerances (0 < rtol < 1, atol > 0).
    max_steps
        the step budget (an integer >= 1, default :data:`DEFAULT_MAX_STEPS`; see
        :mod:`.driver`): a run whose estimate exceeds it is refused before it starts, one
        that reaches it (or projects more than twice as much) stops with a BudgetError.
    sensitivities
        parameter names (default none): integrate the forward sensitivities of the state to
        them beside it (:mod:`.sensitivity`); the trajectory then carries
        ``traj.sensitivity(column, name)``.
    """

    method: str = "DOP853"
    rtol: float = 1e-10
    atol: float = 1e-12
    max_steps: int = DEFAULT_MAX_STEPS
    sensitivities: tuple[str, ...] = ()

    name: ClassVar[str] = "ode"
    summary: ClassVar[str] = "step the equations with scipy's solve_ivp (any horizon)"
    rtol_meaning: ClassVar[str] = "solve_ivp's relative local error tolerance on the state"

    def __post_init__(self) -> None:
        check_solver_options(self)
        object.__setattr__(self, "max_steps", check_budget("max_steps", self.max_steps))
        object.__setattr__(self, "sensitivities", check_names(self.sensitivities))

    @classmethod
    def auto_preference(cls, problem: Problem, t_end: float) -> float | None:
        return 1.0 if problem.is_kinematic else None

    def run(self, problem: Problem, times: np.ndarray) -> Trajectory:
        model, control, state, physical = (
            problem.model, problem.control, problem.state, problem.physical
        )
        p = model.params
        wheels = physical is not None and physical.h1 is not None and physical.h2 is not None
        c1, c2 = p.c1, p.c2
        dv1 = model.dv1

        def rhs(t, y):
            v1, psi = y[0], y[1]
            phi, dphi, ddphi = control.phi(t), control.dphi(t), control.ddphi(t)
            omega = kinematics.omega(phi, dphi, v1, c1, c2)
            v2 = kinematics.v2(omega, c1)
            spsi, cpsi = np.sin(psi), np.cos(psi)
            derivative = [
                float(dv1(phi, dphi, ddphi, v1)),
                omega,
                v1 * cpsi - v2 * spsi,
                v1 * spsi + v2 * cpsi,
            ]
            if wheels:
                u2 = kinematics.u2(phi, v1, v2)
                h1, h2, b1, b2 = physical.h1, physical.h2, physical.b1, physical.b2
                derivative += [
                    (b1 * omega - v1) / h1,
                    (-b1 * omega - v1) / h1,
                    (b2 * (dphi + omega) - u2) / h2,
                    (-b2 * (dphi + omega) - u2) / h2,
                ]
            return derivative

        y0 = [state.v1, state.psi, state.x, state.y] + ([0.0] * 4 if wheels else [])
        t_end = float(times[-1])
        budget = StepBudget(
            self.max_steps, t_end, minimum_steps(problem, t_end, self.method, self.rtol),
            samples=times.size, what=f"steps of {self.method}",
            why=_why(problem, t_end, self.method),
            hint="use an implicit method (Radau, BDF, LSODA)"
            if _stiff(problem, t_end, self.method, self.rtol) else "",
        )  # fmt: skip
        system = None
        if self.sensitivities:
            system = SensitivitySystem(problem, self.sensitivities, rhs, len(y0))
            rhs, y0 = system.rhs, system.y0(y0)
        states = self._integrate(rhs, y0, times, budget)
        sensitivities = {}
        if system is not None:
            states, sensitivities = system.split(times, states)
        stats = {"engine": self.name, "method": self.method, "rtol": self.rtol,
                 "atol": self.atol, "nfev": budget.nfev, **budget.stats()}
        trajectory = kinematic_trajectory(model, control, times, states, stats=stats)
        return trajectory.replace(sensitivities=sensitivities) if sensitivities else trajectory

    def _integrate(self, rhs, y0, times: np.ndarray, budget: StepBudget) -> np.ndarray:
        """Step the solver to t_end, sampling its dense output at ``times``; budgeted."""
        t_end = budget.t_end
        with np.errstate(all="ignore"):
            solver = _SOLVERS[self.method](rhs, 0.0, y0, t_end, rtol=self.rtol, atol=self.atol)
            out = np.empty((len(y0), times.size))
            k = int(np.searchsorted(times, 0.0, side="right"))  # samples at t = 0
            out[:, :k] = np.asarray(y0, dtype=float)[:, None]
            for _, t, dense in budget.steps_of(solver):
                k = sample_dense(out, times, k, t, dense)
            out[:, k:] = solver.y[:, None]
            budget.absorb(solver)
        if not np.all(np.isfinite(out)):
            raise IntegrationError("integration produced non-finite values (overflow)")
        return out


def check_budget(name: str, value) -> int:
    """A work budget: an integer >= 1 (InvalidParameterError quoting the value otherwise)."""
    return integer_at_least(name, value, 1)


def _rates(problem: Problem, t_end: float | None = None) -> tuple[bool, float, float]:
    """(varying, int_0^T |A - C| dt, frequency): whether phi varies, the stiffness over a
    period, and the mean over [0, t_end] of (Omega + |omega|) / Omega, the rate at which the
    heading turns against the control's (1 without t_end).

    (2.6) is linear: over a period v1(s) = e^R(s) (u + J(s)) with R = int (A - C),
    J = int e^-R (D - B), so the period starts follow u_{n+1} = a u_n + b with a = e^R(T),
    b = a J(T), and omega = g v1 + h is known in each period from u_n (trapezoidal rule on
    1025 points; evaluated at a few dozen periods and averaged over n).
    """
    control, model = problem.control, problem.model
    T = float(control.period)
    s = np.linspace(0.0, T, 1025)
    with np.errstate(all="ignore"):
        phi, dphi, ddphi = control.phi(s), control.dphi(s), control.ddphi(s)
        dphi = np.asarray(dphi, dtype=float) + 0 * s
        c = model.coefficients(phi, dphi, ddphi)
        r = np.asarray(c.A - c.C, dtype=float) + 0 * s
        q = np.asarray(c.D - c.B, dtype=float) + 0 * s
        stiffness = float(np.mean(np.abs(r))) * T if np.all(np.isfinite(r)) else math.inf
        varying = bool(np.any(dphi != 0.0))
        if t_end is None or not math.isfinite(stiffness):
            return varying, stiffness, 1.0
        R = _cumulative(r, s)
        J = _cumulative(np.exp(-R) * q, s)
        a, b = math.exp(R[-1]), math.exp(R[-1]) * J[-1]
        periods = max(1.0, math.floor(t_end / T) * 1.0)  # a float: t_end may be 1e300
        n = np.unique(np.concatenate([np.linspace(0, periods - 1, 17),
                                      np.geomspace(1, periods, 17) - 1]).round())
        if a == 1.0:
            u = problem.state.v1 + n * b
        else:
            fixed = b / (1.0 - a)
            u = fixed + (problem.state.v1 - fixed) * a**n
        g, h = kinematics.omega_rates(phi, dphi, model.params.c1, model.params.c2)
        omega = g * np.exp(R) * (u[:, None] + J) + h
        rate = np.mean(np.abs(omega), axis=1) * T / (2.0 * math.pi) + 1.0
        weights = np.diff(n, prepend=n[0]) + np.diff(n, append=n[-1]) + 1.0
        frequency = float(np.sum(rate * weights) / np.sum(weights))
    return varying, stiffness, frequency if math.isfinite(frequency) else 1.0


def _cumulative(values: np.ndarray, s: np.ndarray) -> np.ndarray:
    """int_0^s values (trapezoidal rule), from 0."""
    steps = 0.5 * (values[1:] + values[:-1]) * np.diff(s)
    return np.concatenate([[0.0], np.cumsum(steps)])


def minimum_steps(problem: Problem, t_end: float, method: str, rtol: float = 1e-10) -> float:
    """The estimated steps of a run over [0, t_end] (:func:`.driver.estimate_steps`)."""
    varying, stiffness, frequency = _rates(problem, t_end)
    periods = t_end / float(problem.control.period)
    return estimate_steps(periods, method, rtol, varying=varying, stiffness=stiffness,
                          frequency=frequency)


def _why(problem: Problem, t_end: float, method: str) -> str:
    varying, stiffness, frequency = _rates(problem, t_end)
    periods = t_end / float(problem.control.period)
    text = f"{periods:.3g} periods of the control"
    if frequency > 1.5:
        text += f", the heading turning {frequency:.3g} times as fast as the control"
    if _stiff(problem, t_end, method):
        text += f", int |A - C| dt = {stiffness * periods:.3g} (stiff)"
    return text


def _stiff(problem: Problem, t_end: float, method: str, rtol: float = 1e-10) -> bool:
    """True when the stability limit of an explicit method sets the estimate of the steps."""
    if method not in EXPLICIT:
        return False
    varying, stiffness, frequency = _rates(problem, t_end)
    periods = t_end / float(problem.control.period)
    accuracy = estimate_steps(periods, method, rtol, varying=varying, frequency=frequency)
    return stability_steps(periods, stiffness) > accuracy
