"""The ``"ode"`` engine: step the reduced equation and the reconstruction with solve_ivp.

The state is (v1, psi, x, y) and, when the wheel radii are known (``PhysicalParams`` with h1,
h2), the four wheel angles of (2.2):

    v1'  = (A - C) v1 - B + D                          (2.6)
    psi' = omega = g v1 + h                             (2.7), g, h from model.kinematics
    x'   = v1 cos psi - v2 sin psi,   y' = v1 sin psi + v2 cos psi,   v2 = -c1 omega
    h1 phi11' = b1 omega - v1,        h1 phi12' = -b1 omega - v1
    h2 phi21' = b2 (phi' + omega) - u2,  h2 phi22' = -b2 (phi' + omega) - u2

``rtol`` and ``atol`` are solve_ivp's local error tolerances on that state.

Work budget (``max_steps``).  Before it starts, the engine estimates a lower bound of the
steps the run needs -- two per period of a non-constant control (a step resolves at most half
an oscillation) and, for the explicit methods, int |A - C| dt / 7 (the stability limit
h |A - C| <= 7 of DOP853; RK45 and RK23 need more) -- and refuses when it exceeds
``max_steps``.  While stepping it counts the steps, and after :data:`PROJECT_AFTER` steps it
also refuses when the rate so far projects more than ``PROJECTION_FACTOR * max_steps`` steps
over [0, t_end] (steps so small that the run would not end).  Raise ``max_steps`` to allow
longer runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, Radau

from .._validate import finite_float
from ..errors import BudgetError, IntegrationError, InvalidParameterError
from ..model import kinematics
from ..trajectory import Trajectory
from .base import Engine, Problem, register_engine

__all__ = ["ODE", "METHODS", "check_tolerances", "check_solver_options", "DEFAULT_MAX_STEPS",
           "minimum_steps"]

#: the solve_ivp methods accepted (scipy's step-by-step solvers of the same names)
_SOLVERS = {"DOP853": DOP853, "RK45": RK45, "RK23": RK23, "Radau": Radau, "BDF": BDF,
            "LSODA": LSODA}
METHODS = tuple(_SOLVERS)
#: explicit methods: their steps are bounded by stability, h |A - C| <= _STABILITY
_EXPLICIT = ("DOP853", "RK45", "RK23")
_STABILITY = 7.0
#: default step budget of the ODE engine (fig5 over t = 4000 takes about 44,000 steps)
DEFAULT_MAX_STEPS = 50_000
#: steps after which the rate of progress is projected over [0, t_end] (every 100 steps)
PROJECT_AFTER = 500
PROJECTION_FACTOR = 2.0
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

    Options:
        method: one of :data:`METHODS` (scipy's solvers of those names).
        rtol, atol: the solver's local error tolerances (0 < rtol < 1, atol > 0).
        max_steps: the step budget (an integer >= 1, default :data:`DEFAULT_MAX_STEPS`): a run
            whose lower-bound estimate exceeds it is refused before it starts, one that reaches
            it (or projects more than twice as many steps) stops with an IntegrationError.
    """

    method: str = "DOP853"
    rtol: float = 1e-10
    atol: float = 1e-12
    max_steps: int = DEFAULT_MAX_STEPS

    name: ClassVar[str] = "ode"
    summary: ClassVar[str] = "step the equations with scipy's solve_ivp (any horizon)"
    rtol_meaning: ClassVar[str] = "solve_ivp's relative local error tolerance on the state"

    def __post_init__(self) -> None:
        check_solver_options(self)
        object.__setattr__(self, "max_steps", check_budget("max_steps", self.max_steps))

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
        needed = minimum_steps(problem, t_end, self.method)
        if needed > self.max_steps:
            raise BudgetError(
                f"the run needs at least {needed:.3g} steps of {self.method} over "
                f"[0, {t_end:g}] ({_why(problem, t_end, self.method)}), more than "
                f"max_steps={self.max_steps}: raise max_steps, shorten t_end"
                + (" or use an implicit method (Radau, BDF, LSODA)"
                   if self.method in _EXPLICIT else ""),
                "max_steps",
            )
        states, nfev = self._integrate(rhs, y0, times, t_end)
        return Trajectory.from_states(
            model, control, times, states, engine=self.name, method=self.method,
            rtol=self.rtol, atol=self.atol, nfev=nfev,
        )  # fmt: skip

    def _integrate(self, rhs, y0, times: np.ndarray, t_end: float) -> tuple[np.ndarray, int]:
        """Step the solver to t_end, sampling its dense output at ``times``; budgeted."""
        with np.errstate(all="ignore"):
            solver = _SOLVERS[self.method](rhs, 0.0, y0, t_end, rtol=self.rtol, atol=self.atol)
            out = np.empty((len(y0), times.size))
            k = int(np.searchsorted(times, 0.0, side="right"))  # samples at t = 0
            out[:, :k] = np.asarray(y0, dtype=float)[:, None]
            steps = 0
            while solver.status == "running":
                if steps >= self.max_steps:
                    raise BudgetError(
                        f"stopped at t = {solver.t:.6g} of {t_end:g} after max_steps="
                        f"{self.max_steps} steps of {self.method}: raise max_steps",
                        "max_steps",
                    )
                if steps >= PROJECT_AFTER and steps % 100 == 0:
                    projected = steps * t_end / solver.t if solver.t > 0 else math.inf
                    if projected > PROJECTION_FACTOR * self.max_steps:
                        raise BudgetError(
                            f"at t = {solver.t:.6g} after {steps} steps of {self.method} the "
                            f"run projects {projected:.3g} steps over [0, {t_end:g}], more "
                            f"than {PROJECTION_FACTOR:g} x max_steps={self.max_steps}: the "
                            "steps are too small (raise max_steps or shorten t_end)",
                            "max_steps",
                        )
                message = solver.step()
                steps += 1
                if solver.status == "failed":
                    raise IntegrationError(
                        f"integration failed at t = {solver.t:.6g}: {message}")
                if not np.all(np.isfinite(solver.y)):
                    raise IntegrationError(
                        f"integration produced non-finite values (overflow) at t = "
                        f"{solver.t:.6g}"
                    )
                j = int(np.searchsorted(times, solver.t, side="right"))
                if j > k:
                    out[:, k:j] = solver.dense_output()(times[k:j])
                    k = j
            out[:, k:] = solver.y[:, None]
        if not np.all(np.isfinite(out)):
            raise IntegrationError("integration produced non-finite values (overflow)")
        return out, int(solver.nfev)


def check_budget(name: str, value) -> int:
    """A work budget: an integer >= 1 (InvalidParameterError quoting the value otherwise)."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise InvalidParameterError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def _rates(problem: Problem) -> tuple[float, float]:
    """(varying, int_0^T |A - C| dt): whether phi varies, and the stiffness over a period."""
    control, model = problem.control, problem.model
    T = float(control.period)
    s = np.linspace(0.0, T, 1025)
    with np.errstate(all="ignore"):
        dphi = np.asarray(control.dphi(s), dtype=float)
        c = model.coefficients(control.phi(s), dphi, control.ddphi(s))
        a = np.abs(np.asarray(c.A - c.C, dtype=float))
    stiffness = float(np.mean(a)) * T if np.all(np.isfinite(a)) else math.inf
    return bool(np.any(dphi != 0.0)), stiffness


def minimum_steps(problem: Problem, t_end: float, method: str) -> float:
    """A lower bound of the steps a run over [0, t_end] takes (see the module docstring)."""
    varying, stiffness = _rates(problem)
    periods = t_end / float(problem.control.period)
    steps = 2.0 * periods if varying else 1.0
    if method in _EXPLICIT:
        steps = max(steps, stiffness * periods / _STABILITY)
    return steps


def _why(problem: Problem, t_end: float, method: str) -> str:
    varying, stiffness = _rates(problem)
    periods = t_end / float(problem.control.period)
    text = f"{periods:.3g} periods of the control"
    if method in _EXPLICIT:
        text += f", int |A - C| dt = {stiffness * periods:.3g} (stiff)"
    return text
