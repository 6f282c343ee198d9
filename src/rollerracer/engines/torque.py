"""The ``"torque"`` engine: the hinge driven by a torque (or a servo), phi a coordinate.

State (phi, phi', v1, psi, x, y), integrated with solve_ivp:

    tau   = control.torque(t, phi, phi')                 (HarmonicTorque, FourierTorque, Servo)
    phi'' = (tau - tau0(phi, phi', v1)) / m(phi)          from the Lagrange equation of phi
    v1'   = v1' of (2.6) at that phi''
    psi' = omega,  x' = v1 cos psi - v2 sin psi,  y' = v1 sin psi + v2 cos psi

with m, tau0 and (2.6) generated from the derivation (:mod:`rollerracer.model.hinge`).  The
trajectory has the columns of the kinematic model plus the energy columns.  The run stops
where the knife edges become singular (S1 = c1 cos phi + c2 = 0) or the hinge inertia m(phi)
is not positive (a sign change of S1 m between the ends of a step, located on the dense
output): the trajectory ends at its last sample before that instant and carries a
``singular_stop`` event (time, phi, which of the two).  Wheel angles are not integrated by
this engine.

Work budget (``max_steps``): the step budget of :mod:`.driver`, as the ode engine's (the
steps the accuracy needs per period of the control, estimated before the run).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, Radau
from scipy.optimize import brentq

from ..errors import IntegrationError, InvalidParameterError
from ..hinge_control import Servo, is_torque_control
from ..model import kinematics
from ..model.hinge import Hinge, driven_energy_columns, driven_rates
from ..trajectory import Event, Trajectory
from .base import Engine, Problem, register_engine
from .driver import DEFAULT_MAX_STEPS, StepBudget, estimate_steps, sample_dense
from .ode import check_budget, check_solver_options

__all__ = ["Torque", "initial_hinge_state", "default_hinge_state"]

_SOLVERS = {"DOP853": DOP853, "RK45": RK45, "RK23": RK23, "Radau": Radau, "BDF": BDF,
            "LSODA": LSODA}


def default_hinge_state(control, phi: float | None = None, dphi: float | None = None):
    """(phi_0, phi'_0) of a torque control: the given values, else the servo reference's at
    t = 0, else 0."""
    phi0, dphi0 = (control.initial() if isinstance(control, Servo) else (0.0, 0.0))
    return (phi0 if phi is None else phi, dphi0 if dphi is None else dphi)


def initial_hinge_state(problem: Problem) -> tuple[float, float]:
    """(phi_0, phi'_0): the state's values, else the servo reference's at t = 0, else 0."""
    return default_hinge_state(problem.control, problem.state.phi, problem.state.dphi)


@register_engine
@dataclass(frozen=True)
class Torque(Engine):
    """A scipy solver on (phi, phi', v1, psi, x, y) under a hinge torque control.

    Options: ``method``, ``rtol``, ``atol`` as the ode engine's; ``max_steps`` the step
    budget (:mod:`.driver`, default :data:`~.driver.DEFAULT_MAX_STEPS`).
    """

    method: str = "DOP853"
    rtol: float = 1e-10
    atol: float = 1e-12
    max_steps: int = DEFAULT_MAX_STEPS

    name: ClassVar[str] = "torque"
    summary: ClassVar[str] = "hinge driven by a torque or a servo (phi is a coordinate)"
    rtol_meaning: ClassVar[str] = "solve_ivp's relative local error tolerance on the state"

    def __post_init__(self) -> None:
        check_solver_options(self)
        object.__setattr__(self, "max_steps", check_budget("max_steps", self.max_steps))

    def check(self, problem: Problem) -> None:
        if not is_torque_control(problem.control):
            raise InvalidParameterError(
                f"the 'torque' engine needs a hinge torque control (torque or servo), got "
                f"{problem.control!r}"
            )
        self.refuse_friction(problem)

    @classmethod
    def auto_preference(cls, problem: Problem, t_end: float) -> float | None:
        return 1.0 if is_torque_control(problem.control) and problem.friction is None else None

    def run(self, problem: Problem, times: np.ndarray) -> Trajectory:
        model, control, state = problem.model, problem.control, problem.state
        p = model.params
        hinge = Hinge(model)
        phi0, dphi0 = initial_hinge_state(problem)

        def rhs(t, y):
            phi, dphi, v1, psi = y[0], y[1], y[2], y[3]
            _, ddphi, dv1 = driven_rates(model, control, t, phi, dphi, v1)
            omega = kinematics.omega(phi, dphi, v1, p.c1, p.c2)
            v2 = kinematics.v2(omega, p.c1)
            cpsi, spsi = np.cos(psi), np.sin(psi)
            return [dphi, float(ddphi), float(dv1), float(omega),
                    v1 * cpsi - v2 * spsi, v1 * spsi + v2 * cpsi]  # fmt: skip

        def singular(y):
            return kinematics.S1(y[0], p.c1, p.c2) * hinge.inertia(y[0])

        if not (kinematics.S1(phi0, p.c1, p.c2) != 0 and hinge.inertia(phi0) > 0):
            raise InvalidParameterError(
                f"phi_0 = {phi0:g} is singular: S1 = {float(kinematics.S1(phi0, p.c1, p.c2)):.3g},"
                f" hinge inertia m = {float(hinge.inertia(phi0)):.3g} (must be > 0)"
            )
        y0 = [phi0, dphi0, state.v1, state.psi, state.x, state.y]
        t_end = float(times[-1])
        periods = t_end / float(control.period)
        frequency, stiffness = _hinge_rates(model, control, phi0, dphi0, state.v1)
        budget = StepBudget(
            self.max_steps, t_end,
            estimate_steps(periods, self.method, self.rtol, frequency=frequency,
                           stiffness=stiffness),
            samples=times.size, what=f"steps of {self.method}",
            why=f"{periods:.3g} periods of the control"
            + (f", the hinge {frequency:.3g} times as fast" if frequency > 1.5 else ""),
        )  # fmt: skip
        out = np.empty((6, times.size))
        k = int(np.searchsorted(times, 0.0, side="right"))
        out[:, :k] = np.asarray(y0, dtype=float)[:, None]
        events: list[Event] = []
        with np.errstate(over="ignore", invalid="ignore"):
            solver = _SOLVERS[self.method](rhs, 0.0, y0, t_end, rtol=self.rtol, atol=self.atol)
            before = float(singular(y0))
            for t_old, t, dense in budget.steps_of(solver):
                after = float(singular(solver.y))
                if before * after <= 0:
                    # the model breaks down here: the run ends, and says where and why
                    t_hit = brentq(lambda s, f=dense: float(singular(f(s))), t_old, t)
                    k = sample_dense(out, times, k, np.nextafter(t_hit, -np.inf), dense)
                    events.append(_singular_stop(t_hit, float(dense(t_hit)[0]), p, hinge))
                    times, out = times[:k], out[:, :k]
                    break
                before = after
                k = sample_dense(out, times, k, t, dense)
            else:
                out[:, k:] = solver.y[:, None]
            budget.absorb(solver)
        if not np.all(np.isfinite(out)):
            raise IntegrationError("integration produced non-finite values (overflow)")
        t = times
        phi, dphi, v1, psi, x, y = out
        _, ddphi, _ = driven_rates(model, control, t, phi, dphi, v1)
        lambda1, lambda2 = model.multipliers(phi, dphi, ddphi, v1)
        omega = kinematics.omega(phi, dphi, v1, p.c1, p.c2)
        stats = {"engine": self.name, "method": self.method, "rtol": self.rtol,
                 "atol": self.atol, "nfev": budget.nfev, **budget.stats()}
        return Trajectory(
            t=t, phi=phi, dphi=dphi, v1=v1, v2=kinematics.v2(omega, p.c1), omega=omega,
            psi=psi, x=x, y=y, lambda1=lambda1, lambda2=lambda2,
            extra=driven_energy_columns(model, control, t, phi, dphi, v1),
            params=p, control=control, stats=stats, events=events,
            info={"hinge": "torque-driven (phi is a coordinate)"},
        )  # fmt: skip


def _singular_stop(t_hit: float, phi: float, p, hinge: Hinge) -> Event:
    """The ``singular_stop`` event where the hinge reached S1 = 0 or m(phi) = 0."""
    s1 = float(kinematics.S1(phi, p.c1, p.c2))
    why = "S1 = c1 cos phi + c2 = 0" if abs(s1) <= 1e-6 * (abs(p.c1) + abs(p.c2)) \
        else "the hinge inertia m(phi) = 0"
    return Event(t_hit, "singular_stop", {"phi": phi, "why": why})


def _hinge_rates(model, control, phi0: float, dphi0: float, v1: float) -> tuple[float, float]:
    """(frequency, stiffness) of the hinge for the step estimate: the eigenvalues lambda of
    the Jacobian of (phi', phi'') with respect to (phi, phi') at the initial state (a servo:
    on its reference), at 16 times of the first period (a servo's gains make the hinge ring
    or decay faster than the control): the mean max |lambda| in units of the control's
    angular frequency (at least 1), and the mean max |Re lambda| times the period."""
    T = float(control.period)
    t = np.linspace(0.0, T, 16, endpoint=False)
    eps = 1e-6
    with np.errstate(all="ignore"):
        if isinstance(control, Servo):  # a servo keeps the hinge near its reference
            phi = np.asarray(control.reference.phi(t), float) + 0 * t
            dphi = np.asarray(control.reference.dphi(t), float) + 0 * t
        else:
            phi, dphi = phi0 + 0 * t, dphi0 + 0 * t
        speed = v1 + 0 * t
        base = driven_rates(model, control, t, phi, dphi, speed)[1]
        d_phi = (driven_rates(model, control, t, phi + eps, dphi, speed)[1] - base) / eps
        d_dphi = (driven_rates(model, control, t, phi, dphi + eps, speed)[1] - base) / eps
        jacobians = np.zeros((t.size, 2, 2))
        jacobians[:, 0, 1] = 1.0
        jacobians[:, 1, 0] = d_phi
        jacobians[:, 1, 1] = d_dphi
        if not np.all(np.isfinite(jacobians)):
            return 1.0, 0.0
        lam = np.linalg.eigvals(jacobians)
    frequency = float(np.mean(np.max(np.abs(lam), axis=1))) * T / (2.0 * np.pi)
    stiffness = float(np.mean(np.max(np.abs(lam.real), axis=1))) * T
    return max(1.0, frequency), stiffness
