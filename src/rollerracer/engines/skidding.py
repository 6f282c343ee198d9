"""The skidding engine: stick/slip motion of the wheel pairs under Coulomb friction.

Each wheel pair i is in one of two modes (equations derived in
:mod:`rollerracer.symbolic.skidding`, generated into ``model/_generated_skid.py``):

* **stick**: the knife edge holds (lateral velocity s_i = 0), the ground supplies the lateral
  reaction F_i needed (F1 = lambda1, F2 = -lambda2 of the paper), valid while |F_i| <= mu N_i;
* **slip**: s_i is a free coordinate and the pair feels F_i = -mu N_i sigma_i, sigma_i = sign(s_i)
  fixed over the segment.

The state integrated is (v1, s1, s2, psi, x, y) plus four running integrals: the hinge work
int tau phi' dt, the viscous dissipation int 2R dt, the skidding dissipation
int -(F1 s1 + F2 s2) dt and the path length of the hinge int |P'| dt.  Mode switches are
located by solve_ivp's event location (terminal events, one segment per mode):

* stick -> slip when F_i reaches +-mu N_i; the pair then slips with sigma_i = -sign(F_i) (the
  direction in which the reaction it can no longer supply would have held it);
* slip -> stick when s_i returns to 0: the sticking reaction needed there, with the other pair
  in its current mode, is computed; inside the cone (|F_i| <= mu N_i) the pair sticks,
  otherwise it keeps slipping the other way (sigma_i = -sign(F_i)).

A pair with mu N_i = 0 slips for ever (no events).  ``width`` replaces the hybrid law by the
smooth one F_i = -mu N_i tanh(s_i / width), both pairs always "slipping" (an implicit method,
since the law is stiff for small widths); it converges to the hybrid motion as width -> 0.

**Torque-driven hinge.**  With a torque control (:class:`~rollerracer.hinge_control.
HarmonicTorque`, ``FourierTorque``, ``TabulatedTorque``, ``Servo``) phi is a coordinate: the state
gains (phi, phi'), the torque tau = control.torque(t, phi, phi') is the generalized force on phi
and each mode gives phi'' (the ``driven_`` functions of the generated module, the same Lagrange
equations solved for phi'' instead of tau).  The events are the same.  While both pairs stick,
the knife edges are singular where S1 = c1 cos phi + c2 = 0; the run stops there with an error.

**Work budget.**  ``max_steps`` is the step budget of :mod:`.driver`, as the ode engine's;
every mode switch (a restart of the solver) counts one unit of it too, so a run that chatters
(switches ever closer together) is stopped by the same budget that bounds the steps.

**Events.**  The engine's Trajectory carries the switches as events: ``skid_start`` (a pair
starts to slip; at t = 0 for a pair that slips from the start), ``skid_stop``,
``skid_reverse``, each with the pair and the mode after it, and ``slip_onset`` at the first
slip.

**Wheels.**  When the wheel radii are known the four wheel angles are integrated too (they roll
without slipping along the wheel planes; a lateral skid does not turn them).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from scipy.integrate import DOP853, LSODA, RK23, RK45, Radau
from scipy.optimize import brentq

from .._validate import finite_float, integer_at_least
from ..control import Control
from ..errors import IntegrationError, InvalidParameterError
from ..friction import Coulomb
from ..hinge_control import is_torque_control
from ..model import _generated_skid as gen
from ..params import PhysicalParams
from ..trajectory import WHEEL_COLUMNS, Event, Trajectory, register_column
from .base import Engine, Problem, register_engine
from .driver import DEFAULT_MAX_STEPS, StepBudget, estimate_steps
from .ode import check_budget, check_solver_options
from .torque import default_hinge_state

__all__ = [
    "Skidding",
    "skid_trajectory",
    "skid_events",
    "SkidRun",
    "Switch",
    "hybrid_run",
    "normal_loads",
    "physical_arguments",
    "MODE_FUNCTIONS",
]

#: generated function of each mode (pair 1 slips, pair 2 slips)
MODE_FUNCTIONS = {
    (False, False): gen.mode_stick_stick,
    (True, False): gen.mode_slip_stick,
    (False, True): gen.mode_stick_slip,
    (True, True): gen.mode_slip_slip,
}
#: the same for float arguments, used by the right-hand side
SCALAR_MODE_FUNCTIONS = {
    (False, False): gen.mode_stick_stick_scalar,
    (True, False): gen.mode_slip_stick_scalar,
    (False, True): gen.mode_stick_slip_scalar,
    (True, True): gen.mode_slip_slip_scalar,
}
#: the modes of the torque-driven hinge: tau given, phi'' unknown
DRIVEN_MODE_FUNCTIONS = {
    (False, False): gen.driven_mode_stick_stick,
    (True, False): gen.driven_mode_slip_stick,
    (False, True): gen.driven_mode_stick_slip,
    (True, True): gen.driven_mode_slip_slip,
}
DRIVEN_SCALAR_MODE_FUNCTIONS = {
    (False, False): gen.driven_mode_stick_stick_scalar,
    (True, False): gen.driven_mode_slip_stick_scalar,
    (False, True): gen.driven_mode_stick_slip_scalar,
    (True, True): gen.driven_mode_slip_slip_scalar,
}
#: indices in the state vector; a torque-driven run appends (phi, phi'), a run with known
#: wheel radii then the four wheel angles
V1, S1, S2, PSI, X, Y, WORK, VISCOUS, SKID, PATH = range(10)
PHI, DPHI = 10, 11
#: the step-by-step solvers of scipy accepted as ``method``
SOLVERS = {"DOP853": DOP853, "RK45": RK45, "RK23": RK23, "Radau": Radau, "LSODA": LSODA}
#: points per period of the control at which the event functions are checked (as slip_onset)
SCAN_PER_PERIOD = 256
#: consecutive switches closer than this (in periods) count as one chattering burst
_BURST = 1e-12


def normal_loads(friction: Coulomb, physical: PhysicalParams | None) -> tuple[float, float]:
    """(N1, N2): the loads given to ``friction``, or the static split of the weight under g.

    The split (derived in :func:`rollerracer.symbolic.skidding.static_normal_loads`) assumes
    the racer at rest with phi = 0 on a level floor, the hinge stiff in pitch and no load
    transfer during the motion.

    Raises:
        InvalidParameterError: loads from gravity without physical parameters, or a split that
            leaves a pair without load.
    """
    if friction.normal_loads is not None:
        return friction.normal_loads
    if not isinstance(physical, PhysicalParams):
        raise InvalidParameterError(
            f"normal loads from gravity g = {friction.gravity!r} need the masses and lengths "
            "(PhysicalParams); these parameters are reduced only: give normal_loads=(N1, N2)"
        )
    p = physical
    split = gen.static_normal_loads(p.m1, p.m2, p.a1, p.a2, p.c1, p.c2, friction.gravity)
    n1, n2 = (float(n) for n in split)
    if not (n1 > 0 and n2 > 0):
        raise InvalidParameterError(
            f"the static split of the weight gives N1 = {n1!r}, N2 = {n2!r}: a wheel pair is "
            "unloaded (the centre of mass is not between the axles)"
        )
    return n1, n2


def physical_arguments(physical: PhysicalParams) -> tuple[float, ...]:
    """The parameters of the generated functions: (m1, m2, a1, a2, c1, c2, I1, I2, b1, b2,
    k1, k2) with k_i = kappa_i / h_i^2."""
    p = physical
    k1 = p.kappa1 / p.h1**2 if p.h1 is not None else 0.0
    k2 = p.kappa2 / p.h2**2 if p.h2 is not None else 0.0
    return (p.m1, p.m2, p.a1, p.a2, p.c1, p.c2, p.I1, p.I2, p.b1, p.b2, k1, k2)


@dataclass(frozen=True)
class Switch:
    """One mode switch: time, wheel pair, kind (``"slip"``, ``"stick"`` or ``"reverse"``)."""

    t: float
    pair: int
    kind: str


@dataclass(frozen=True, eq=False)
class SkidRun:
    """A stick/slip run sampled at ``t`` (arrays), with its switches.

    Attributes:
        t, phi, dphi, v1, v2, omega, psi, x, y: as in a Trajectory (v2, omega from s1, s2).
        s1, s2: lateral velocities of the wheel pairs (0 while sticking).
        slip1, slip2: 1.0 while that pair slips, else 0.0.
        F1, F2: lateral forces on the pairs along n1, n2 (lambda1 = F1, lambda2 = -F2).
        tau: hinge torque that enforces phi(t).
        kinetic: kinetic energy T.
        hinge_work, viscous, skidding: the running integrals (from t = 0).
        path: path length of the hinge P from t = 0.
        switches: every mode switch, in time order.
        segments: (t_start, t_stop, pair 1 slips, pair 2 slips) of every mode interval.
        limits: (mu N1, mu N2).
        nfev: right-hand-side evaluations.
        wheels: the wheel angles phi11, phi12, phi21, phi22 (shape (4, n)) when the wheel
            radii are known, else None.
        driven: True when the hinge was driven by a torque (phi a coordinate).
        initial_mode: (pair 1 slips, pair 2 slips) at t = 0.
        stats: the work of the run (steps, switches, the estimate and the budget).
    """

    t: np.ndarray
    phi: np.ndarray
    dphi: np.ndarray
    v1: np.ndarray
    v2: np.ndarray
    omega: np.ndarray
    psi: np.ndarray
    x: np.ndarray
    y: np.ndarray
    s1: np.ndarray
    s2: np.ndarray
    slip1: np.ndarray
    slip2: np.ndarray
    F1: np.ndarray
    F2: np.ndarray
    tau: np.ndarray
    kinetic: np.ndarray
    hinge_work: np.ndarray
    viscous: np.ndarray
    skidding: np.ndarray
    path: np.ndarray
    switches: tuple[Switch, ...] = field(default=())
    segments: tuple[tuple[float, float, bool, bool], ...] = field(default=())
    limits: tuple[float, float] = (math.inf, math.inf)
    nfev: int = 0
    wheels: np.ndarray | None = None
    driven: bool = False
    initial_mode: tuple[bool, bool] = (False, False)
    stats: dict = field(default_factory=dict)

    def slip_time(self) -> tuple[float, float, float]:
        """Time during which pair 1, pair 2, and either pair slipped (exact, from the segments)."""
        totals = [0.0, 0.0, 0.0]
        for start, stop, slip1, slip2 in self.segments:
            length = stop - start
            totals[0] += length * slip1
            totals[1] += length * slip2
            totals[2] += length * (slip1 or slip2)
        return totals[0], totals[1], totals[2]

    @property
    def first_slip(self) -> Switch | None:
        """The first stick -> slip switch (None if the pairs never slip)."""
        return next((s for s in self.switches if s.kind == "slip"), None)


class _Dynamics:
    """Right-hand side and forces of one mode (closure over parameters and control).

    ``driven``: the control gives the hinge torque and phi, phi' are state components (PHI,
    DPHI); otherwise the control prescribes phi(t).  ``wheels``: (h1, h2) when the wheel
    angles are integrated (from index ``wheel_index``).
    """

    def __init__(self, args, control, limits, width: float | None, radii=None) -> None:
        self.args = args
        self.control = control
        self.limits = limits
        self.width = width
        self.viscous = args[-2] > 0 or args[-1] > 0
        self.driven = is_torque_control(control)
        self.functions = DRIVEN_MODE_FUNCTIONS if self.driven else MODE_FUNCTIONS
        self.scalar_functions = (
            DRIVEN_SCALAR_MODE_FUNCTIONS if self.driven else SCALAR_MODE_FUNCTIONS
        )
        self.wheel_index = PHI + 2 if self.driven else PHI
        self.radii = radii
        c1, c2, b1, b2 = args[4], args[5], args[8], args[9]
        self.wheel_args = (c1, c2, b1, b2, *radii) if radii is not None else None
        self.size = self.wheel_index + (4 if radii is not None else 0)

    def given(self, mode, signs, s1, s2, tanh=np.tanh):
        """The lateral forces of the slipping pairs: -mu N_i sigma_i (or the smooth law)."""
        if self.width is None:
            return [-self.limits[i] * signs[i] if mode[i] else 0.0 for i in (0, 1)]
        return [-self.limits[0] * tanh(s1 / self.width), -self.limits[1] * tanh(s2 / self.width)]

    def hinge(self, t, y):
        """(phi, phi', third argument of the mode functions) at one instant: phi'' of the
        prescribed angle, or the torque of the control at the state's (phi, phi')."""
        control = self.control
        if self.driven:
            phi, dphi = float(y[PHI]), float(y[DPHI])
            return phi, dphi, float(control.torque(t, phi, dphi))
        return float(control.phi(t)), float(control.dphi(t)), float(control.ddphi(t))

    def angles(self, t, states) -> tuple[np.ndarray, np.ndarray]:
        """(phi, phi') at many samples."""
        if self.driven:
            return np.asarray(states[PHI], float), np.asarray(states[DPHI], float)
        return np.asarray(self.control.phi(t), float), np.asarray(self.control.dphi(t), float)

    def forces(self, mode, signs, t, y):
        """(phi, phi', phi'', tau, (dv1, ds1, ds2, F1, F2)) in ``mode`` at (t, y)."""
        phi, dphi, third = self.hinge(t, y)
        v1, s1, s2 = float(y[V1]), float(y[S1]), float(y[S2])
        given = self.given(mode, signs, s1, s2, math.tanh)
        out = self.scalar_functions[mode](
            phi, dphi, third, v1, s1, s2, given[0], given[1], *self.args
        )
        if self.driven:
            return phi, dphi, out[5], third, out[:5]
        return phi, dphi, third, out[5], out[:5]

    def segment_forces(self, mode, signs, t, states) -> np.ndarray:
        """(F1, F2, tau) at many samples of one segment (vectorised)."""
        control = self.control
        phi, dphi = self.angles(t, states)
        if self.driven:
            third = np.asarray(control.torque(t, phi, dphi), float) + 0 * phi
        else:
            third = np.asarray(control.ddphi(t), float)
        v1, s1, s2 = states[V1], states[S1], states[S2]
        given = [g + 0 * v1 for g in self.given(mode, signs, s1, s2)]
        out = self.functions[mode](phi, dphi, third, v1, s1, s2, given[0], given[1], *self.args)
        tau = third if self.driven else out[5]
        return np.array([np.broadcast_to(o, v1.shape) for o in (out[3], out[4], tau)],
                        dtype=float)  # fmt: skip

    def rhs(self, mode, signs):
        driven, wheels = self.driven, self.wheel_args

        def f(t, y):
            phi, dphi, ddphi, tau, (dv1, ds1, ds2, F1, F2) = self.forces(mode, signs, t, y)
            v1, s1, s2, psi = y[V1], y[S1], y[S2], y[PSI]
            v2, omega = gen.body_velocities_scalar(phi, dphi, v1, s1, s2, *self.args)
            two_r = (
                gen.dissipation_rate_scalar(phi, dphi, v1, s1, s2, *self.args)
                if self.viscous
                else 0.0
            )
            c, s = math.cos(psi), math.sin(psi)
            rates = [
                dv1, ds1, ds2, omega,
                v1 * c - v2 * s, v1 * s + v2 * c,
                tau * dphi, two_r, -(F1 * s1 + F2 * s2), math.hypot(v1, v2),
            ]  # fmt: skip
            if driven:
                rates += [dphi, ddphi]
            if wheels is not None:
                rates += gen.wheel_rates_scalar(phi, dphi, v1, s1, s2, *wheels)
            return rates

        return f


def _initial_mode(dyn: _Dynamics, y0):
    """Stick where the cone allows at t = 0; otherwise slip against the reaction needed (a pair
    with mu N_i = 0 always slips)."""
    mode, signs = [False, False], [0.0, 0.0]
    for _ in range(3):
        out = dyn.forces(tuple(mode), signs, 0.0, y0)[4]
        changed = False
        for i in (0, 1):
            force = out[3 + i]
            # a pair without friction (mu N_i = 0) slips for ever, even from F_i = 0
            if not mode[i] and (abs(force) > dyn.limits[i] or dyn.limits[i] == 0):
                mode[i], signs[i], changed = True, -math.copysign(1.0, force), True
        if not changed:
            break
    return tuple(mode), tuple(signs)


def _event_values(dyn: _Dynamics, mode, signs, t, states) -> np.ndarray:
    """The event functions of a mode at many samples, rows tagged by :func:`_event_tags`.

    Each is negative inside the mode and crosses zero upwards at its switch:
    +-F_i - mu N_i for a sticking pair, -sigma_i s_i for a slipping pair with mu N_i > 0.
    """
    rows = []
    forces = None
    for i in (0, 1):
        if not mode[i]:
            if forces is None:
                forces = _forces_at(dyn, mode, signs, t, states)
            rows += [forces[i] - dyn.limits[i], -forces[i] - dyn.limits[i]]
        elif dyn.limits[i] > 0:
            rows.append(-signs[i] * states[S1 + i])
    return np.array(rows, dtype=float).reshape(len(rows), -1)


def _forces_at(dyn: _Dynamics, mode, signs, t, states) -> np.ndarray:
    """(F1, F2) at a few samples: the scalar code point by point (numpy's per-call overhead
    makes the vectorised code slower below a few dozen points)."""
    t = np.atleast_1d(t)
    if t.size > 32:
        return dyn.segment_forces(mode, signs, t, states)[:2]
    out = np.empty((2, t.size))
    for j in range(t.size):
        force = dyn.forces(mode, signs, float(t[j]), states[:, j])[4]
        out[0, j], out[1, j] = force[3], force[4]
    return out


def _event_tags(dyn: _Dynamics, mode) -> list[tuple[int, str]]:
    tags = []
    for i in (0, 1):
        if not mode[i]:
            tags += [(i, "slip"), (i, "slip")]
        elif dyn.limits[i] > 0:
            tags.append((i, "return"))
    return tags


def _first_event(dyn, mode, signs, dense, t_old, t_new, spacing):
    """(t, row) of the first upward zero crossing of an event in (t_old, t_new], or None.

    The step is scanned at sub-intervals no longer than ``spacing`` (so an excursion beyond
    the cone is seen whenever it lasts longer than that, as in :func:`~rollerracer.analysis.
    slip.slip_onset`), and the crossing is located by Brent's method on the dense output.
    """
    n = max(1, int(math.ceil((t_new - t_old) / spacing)))
    ts = np.linspace(t_old, t_new, n + 1)
    if not _event_tags(dyn, mode):
        return None
    values = _event_values(dyn, mode, signs, ts, dense(ts))
    crossing = (values[:, :-1] < 0) & (values[:, 1:] >= 0)
    if not crossing.any():
        return None
    columns = np.flatnonzero(crossing.any(axis=0))
    j = int(columns[0])
    best = None
    for row in np.flatnonzero(crossing[:, j]):

        def g(t, row=row):
            return float(_event_values(dyn, mode, signs, np.array([t]), dense(t)[:, None])[row, 0])

        root = brentq(g, ts[j], ts[j + 1], xtol=4e-16 * max(1.0, abs(ts[j + 1])), rtol=1e-15)
        if best is None or root < best[0]:
            best = (root, int(row))
    return best


def _check_regular(dyn: _Dynamics, t_old: float, t_new: float, dense, spacing: float) -> None:
    """A free hinge must not reach S1 = c1 cos phi + c2 = 0 (checked at the scan points).

    There the two knife edges are parallel (the reactions of the sticking model are
    unbounded), and the velocities (v1, s1, s2) in which every mode is written no longer
    determine the motion of the platforms, in every mode: the run stops with an error (the
    rolling "torque" engine instead ends its trajectory there with a ``singular_stop``
    event; the hybrid loop has no such early end yet).  A prescribed angle is checked once,
    before the run.
    """
    n = max(1, int(math.ceil((t_new - t_old) / spacing)))
    ts = np.linspace(t_old, t_new, n + 1)
    phi = np.asarray(dense(ts)[PHI], float)
    s = dyn.args[4] * np.cos(phi) + dyn.args[5]
    bad = np.flatnonzero(np.sign(s) != np.sign(s[0]))
    if bad.size:
        raise IntegrationError(
            f"the hinge reached a singular angle phi = {phi[bad[0]]:.6g} near t = "
            f"{ts[bad[0]]:.6g}, where S1 = c1 cos phi + c2 = 0: the knife edges are parallel "
            "and the velocities (v1, s1, s2) of the skidding model are singular there"
        )


def hybrid_run(
    physical: PhysicalParams,
    control: Control,
    limits: tuple[float, float],
    times: np.ndarray,
    *,
    v1_0: float = 0.0,
    psi_0: float = 0.0,
    x_0: float = 0.0,
    y_0: float = 0.0,
    phi_0: float | None = None,
    dphi_0: float | None = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    width: float | None = None,
    max_steps: int = DEFAULT_MAX_STEPS,
    method: str = "DOP853",
    scan: int = SCAN_PER_PERIOD,
) -> SkidRun:
    """Integrate the stick/slip motion and sample it at ``times`` (increasing, from 0).

    ``limits`` = (mu N1, mu N2) (``math.inf`` for a pair that never slips); ``width`` selects
    the smooth law (module docstring), integrated with Radau.  ``max_steps`` bounds the steps
    and the mode switches together (:mod:`.driver`); ``scan`` is the number of
    points per period at which the event functions are checked for a crossing.  ``control``
    prescribes phi(t), or gives the hinge torque (then ``phi_0``, ``dphi_0`` start the hinge;
    defaults: a servo's reference at t = 0, else 0; ignored for a prescribed angle).  The
    wheel angles are integrated when ``physical`` gives both wheel radii.

    Raises:
        BudgetError: the steps and switches exceed ``max_steps`` (or are estimated to).
        IntegrationError: the integrator fails, or a burst of switches at one instant
            (chattering).
    """
    times = np.asarray(times, dtype=float)
    args = physical_arguments(physical)
    radii = (physical.h1, physical.h2) if None not in (physical.h1, physical.h2) else None
    dyn = _Dynamics(args, control, limits, width, radii)
    t_end = float(times[-1])
    period = control.period
    spacing = period / scan
    y = np.zeros(dyn.size)
    y[[V1, PSI, X, Y]] = v1_0, psi_0, x_0, y_0
    if dyn.driven:
        y[[PHI, DPHI]] = default_hinge_state(control, phi_0, dphi_0)
        if physical.c1 * math.cos(y[PHI]) + physical.c2 == 0:
            raise InvalidParameterError(
                f"phi_0 = {y[PHI]!r} is singular: S1 = c1 cos phi + c2 = 0"
            )
    if width is None:
        mode, signs = _initial_mode(dyn, y)
        solver_class = SOLVERS[method]
    else:
        mode, signs = (True, True), (0.0, 0.0)
        solver_class = SOLVERS["Radau"]
    initial_mode = (bool(mode[0]), bool(mode[1]))
    periods = t_end / period
    budget = StepBudget(
        max_steps, t_end, estimate_steps(periods, solver_class.__name__, rtol),
        samples=times.size, what=f"steps of {solver_class.__name__}",
        why=f"{periods:.3g} periods of the control",
    )  # fmt: skip
    samples: list[tuple[np.ndarray, np.ndarray, tuple, tuple]] = []
    switches: list[Switch] = []
    segments: list[tuple[float, float, bool, bool]] = []
    t0, burst = 0.0, 0
    while True:
        solver = solver_class(dyn.rhs(mode, signs), t0, y, t_end, rtol=rtol, atol=atol)
        seg_t, seg_y, hit = [], [], None
        # Radau's numerical Jacobian (smooth law) keeps growing its difference factor along
        # state components the right-hand side does not depend on (the running integrals,
        # the wheel angles): harmless overflows there
        steps = budget.steps_of(solver, failure="skidding run failed", ignore_overflow=True)
        for t_old, t_new, dense in steps:
            if dyn.driven:
                _check_regular(dyn, t_old, t_new, dense, spacing)
            hit = None if width is not None else _first_event(
                dyn, mode, signs, dense, t_old, t_new, spacing
            )
            stop = hit[0] if hit is not None else t_new
            last = stop == t_end and hit is None
            inside = times[(times >= t_old) & ((times < stop) | (last & (times == stop)))]
            if seg_t and inside.size and inside[0] == seg_t[-1][-1]:
                inside = inside[1:]
            if inside.size:
                seg_t.append(inside)
                seg_y.append(dense(inside).reshape(dyn.size, -1))
            if hit is not None:
                break
        budget.absorb(solver)
        if seg_t:
            samples.append((np.concatenate(seg_t), np.concatenate(seg_y, axis=1), mode, signs))
        segments.append((t0, hit[0] if hit is not None else t_end, mode[0], mode[1]))
        if hit is None:
            break
        t_stop, row = hit
        y = np.asarray(dense(t_stop), dtype=float).copy()
        i, kind = _event_tags(dyn, mode)[row]
        mode, signs, kind = _switch(dyn, mode, signs, i, kind, t_stop, y)
        switches.append(Switch(t=t_stop, pair=i + 1, kind=kind))
        burst = burst + 1 if t_stop - t0 <= _BURST * period else 0
        if burst > 20:
            raise IntegrationError(
                f"chattering: {len(switches)} mode switches by t = {t_stop:.9g} "
                f"({burst} at one instant); the friction law has no regular continuation here"
            )
        budget.switch(t_stop)
        t0 = t_stop
    run = _assemble(dyn, samples, switches, segments, limits, budget.nfev)
    return dataclasses.replace(run, initial_mode=initial_mode, stats=budget.stats())


def _switch(dyn, mode, signs, i, kind, t, y):
    """The mode after pair ``i`` hit its event at (t, y)."""
    mode, signs = list(mode), list(signs)
    if kind == "slip":
        out = dyn.forces(tuple(mode), tuple(signs), t, y)[4]
        mode[i], signs[i] = True, -math.copysign(1.0, out[3 + i])
        y[S1 + i] = 0.0
        return tuple(mode), tuple(signs), "slip"
    # s_i is back at 0: would sticking hold?
    y[S1 + i] = 0.0
    trial = list(mode)
    trial[i] = False
    out = dyn.forces(tuple(trial), tuple(signs), t, y)[4]
    needed = out[3 + i]
    if abs(needed) <= dyn.limits[i]:
        signs[i] = 0.0
        return tuple(trial), tuple(signs), "stick"
    signs[i] = -math.copysign(1.0, needed)
    return tuple(mode), tuple(signs), "reverse"


def _assemble(dyn: _Dynamics, samples, switches, segments, limits, nfev) -> SkidRun:
    t = np.concatenate([s[0] for s in samples])
    states = np.concatenate([s[1] for s in samples], axis=1)
    slip = np.concatenate([np.tile(np.array(s[2], float)[:, None], s[0].size) for s in samples],
                          axis=1)  # fmt: skip
    forces = np.concatenate(
        [dyn.segment_forces(mode, signs, ts, ys) for ts, ys, mode, signs in samples], axis=1
    )
    phi, dphi = dyn.angles(t, states)
    v1, s1, s2 = states[V1], states[S1], states[S2]
    velocities = gen.body_velocities(phi, dphi, v1, s1, s2, *dyn.args)
    v2, omega = (np.asarray(a, float) for a in velocities)
    kinetic = gen.kinetic_energy(phi, dphi, v1, s1, s2, *dyn.args)
    return SkidRun(
        t=t, phi=phi, dphi=dphi, v1=v1, v2=v2, omega=omega, psi=states[PSI], x=states[X],
        y=states[Y], s1=s1, s2=s2, slip1=slip[0], slip2=slip[1], F1=forces[0], F2=forces[1],
        tau=forces[2], kinetic=np.asarray(kinetic, float), hinge_work=states[WORK],
        viscous=states[VISCOUS], skidding=states[SKID], path=states[PATH],
        switches=tuple(switches), segments=tuple(segments), limits=tuple(limits), nfev=nfev,
        wheels=states[dyn.wheel_index:] if dyn.radii is not None else None, driven=dyn.driven,
    )  # fmt: skip


# --- the engine ---------------------------------------------------------------------------

_SKID_COLUMNS = (
    ("slip1", "1 while wheel pair 1 slips sideways, else 0", "1"),
    ("slip2", "1 while wheel pair 2 slips sideways, else 0", "1"),
    ("s1", "lateral slip velocity of wheel pair 1 along n1 (0 while it sticks)", "speed"),
    ("s2", "lateral slip velocity of wheel pair 2 along n2 (0 while it sticks)", "speed"),
    ("hinge_torque", "deprecated: the column torque (kept for older scripts)", "torque"),
    ("hinge_work", "deprecated: the column work (kept for older scripts)", "energy"),
    ("viscous_dissipation", "deprecated: the column dissipated (kept for older scripts)",
     "energy"),
    ("skid_dissipation", "energy dissipated by skidding (Coulomb) since t = 0", "energy"),
    ("path_length", "length of the path of the hinge P since t = 0", "length"),
)
# "kinetic_energy" is registered by trajectory.py (shared with the energy columns)
for _name, _text, _units in _SKID_COLUMNS:
    register_column(_name, _text, _units, group="skidding")


@register_engine
@dataclass(frozen=True)
class Skidding(Engine):
    """Stick/slip motion under Coulomb friction (``simulate(..., friction=Coulomb(...))``).

    The hinge is a prescribed angle or driven by a torque control (torque, servo; phi then
    is a coordinate, started at the state's phi_0, dphi_0).

    Options: ``method`` (a step-by-step solver of scipy), ``rtol``, ``atol``, ``width`` (None:
    the hybrid Coulomb law; a positive number: the smooth law tanh(s / width)) and ``scan``
    (points per period at which the switching conditions are checked), ``max_steps`` (the
    budget of steps and mode switches, :mod:`.driver`).  The columns
    ``lambda1``, ``lambda2`` hold the lateral forces on the pairs (lambda1 = F1,
    lambda2 = -F2): the knife-edge reactions while a pair sticks, the Coulomb force while it
    slips.
    """

    method: str = "DOP853"
    rtol: float = 1e-10
    atol: float = 1e-12
    width: float | None = None
    scan: int = SCAN_PER_PERIOD
    max_steps: int = DEFAULT_MAX_STEPS

    name: ClassVar[str] = "skidding"
    summary: ClassVar[str] = "stick/slip wheel pairs under Coulomb friction (needs friction=)"
    rtol_meaning: ClassVar[str] = "the solver's relative local error tolerance on the state"

    def __post_init__(self) -> None:
        check_solver_options(self, SOLVERS)
        if self.width is not None:
            width = finite_float("width", self.width)
            if not width > 0:
                raise InvalidParameterError(f"width must be > 0, got {self.width!r}")
            object.__setattr__(self, "width", width)
        integer_at_least("scan", self.scan, 8)
        object.__setattr__(self, "max_steps", check_budget("max_steps", self.max_steps))

    def check(self, problem: Problem) -> None:
        if not (problem.has_angle_control or is_torque_control(problem.control)):
            raise InvalidParameterError(
                "the skidding engine needs a prescribed hinge angle or a hinge torque control "
                f"(torque or servo), got {problem.control!r}"
            )
        if not isinstance(problem.friction, Coulomb):
            raise InvalidParameterError(
                "the skidding engine needs friction=Coulomb(mu=..., normal_loads=(N1, N2) or "
                f"gravity=g), got friction={problem.friction!r}"
            )
        if problem.physical is None:
            raise InvalidParameterError(
                "skidding needs the masses, offsets and central moments of the platforms "
                "(PhysicalParams): once a pair slips the motion depends on more than the "
                "reduced parameters; these are reduced only (the 'toy' preset has them)"
            )
        if problem.has_angle_control:
            problem.model.check_control(problem.control)
        normal_loads(problem.friction, problem.physical)

    @classmethod
    def auto_preference(cls, problem: Problem, t_end: float) -> float | None:
        return 10.0 if isinstance(problem.friction, Coulomb) else None

    def run(self, problem: Problem, times: np.ndarray) -> Trajectory:
        friction, physical, state = problem.friction, problem.physical, problem.state
        loads = normal_loads(friction, physical)
        limits = (friction.mu * loads[0], friction.mu * loads[1])
        run = hybrid_run(
            physical, problem.control, limits, times, v1_0=state.v1, psi_0=state.psi,
            x_0=state.x, y_0=state.y, phi_0=state.phi, dphi_0=state.dphi, rtol=self.rtol,
            atol=self.atol, width=self.width, method=self.method, scan=self.scan,
            max_steps=self.max_steps,
        )  # fmt: skip
        return skid_trajectory(
            run, problem, engine=self.name, method=self.method, rtol=self.rtol,
            atol=self.atol, loads=loads, mu=friction.mu,
        )  # fmt: skip


def skid_trajectory(run: SkidRun, problem: Problem, *, engine, method, rtol, atol, loads, mu):
    """A :class:`Trajectory` of a stick/slip run, with the skidding columns and metadata.

    The energy columns of the other engines are there too: ``torque`` (= hinge_torque),
    ``power`` = tau phi', ``work`` (= hinge_work) and ``dissipated`` (= viscous_dissipation,
    the viscous part only); along the run work = Delta kinetic_energy + dissipated +
    skid_dissipation.  The wheel angles phi11 ... phi22 when the wheel radii are known.
    """
    first = run.first_slip
    extra = {
        "slip1": run.slip1, "slip2": run.slip2, "s1": run.s1, "s2": run.s2,
        "hinge_torque": run.tau, "hinge_work": run.hinge_work, "kinetic_energy": run.kinetic,
        "viscous_dissipation": run.viscous, "skid_dissipation": run.skidding,
        "path_length": run.path, "torque": run.tau, "power": run.tau * run.dphi,
        "work": run.hinge_work, "dissipated": run.viscous,
    }  # fmt: skip
    if run.wheels is not None:
        extra.update(zip(WHEEL_COLUMNS, run.wheels, strict=True))
    info = {
        "mu": mu, "N1": loads[0], "N2": loads[1], "switches": len(run.switches),
        "first_slip_t": first.t if first is not None else float("nan"),
        "first_slip_pair": first.pair if first is not None else 0,
    }  # fmt: skip
    if run.driven:
        info["hinge"] = "torque-driven (phi is a coordinate)"
    stats = {"engine": engine, "method": method, "rtol": rtol, "atol": atol,
             "nfev": run.nfev, **run.stats}
    return Trajectory(
        t=run.t, phi=run.phi, dphi=run.dphi, v1=run.v1, v2=run.v2, omega=run.omega,
        psi=run.psi, x=run.x, y=run.y, lambda1=run.F1, lambda2=-run.F2, extra=extra,
        params=problem.params, control=problem.control, stats=stats, info=info,
        events=skid_events(run),
    )  # fmt: skip


#: the event kind of each kind of :class:`Switch`
_EVENT_KIND = {"slip": "skid_start", "stick": "skid_stop", "reverse": "skid_reverse"}


def skid_events(run: SkidRun) -> tuple[Event, ...]:
    """The switches of a stick/slip run as Trajectory events (module docstring).

    Each carries ``pair`` (1 or 2) and ``mode``, [pair 1 slips, pair 2 slips] after it (so the
    mode intervals follow from the events alone); a pair slipping from t = 0 gives a
    ``skid_start`` at t = 0 with ``initial=True``; the first slip also a ``slip_onset``.
    """
    events: list[Event] = []
    mode = [False, False]
    for i in (0, 1):
        if run.initial_mode[i]:
            mode[i] = True
            events.append(Event(0.0, "skid_start",
                                {"pair": i + 1, "mode": list(mode), "initial": True}))
    for switch in run.switches:
        mode[switch.pair - 1] = switch.kind != "stick"
        events.append(Event(switch.t, _EVENT_KIND[switch.kind],
                            {"pair": switch.pair, "mode": list(mode)}))
    first = next((e for e in events if e.kind == "skid_start"), None)
    if first is not None:
        events.append(Event(first.t, "slip_onset", {"pair": first.detail["pair"]}))
    return tuple(events)
