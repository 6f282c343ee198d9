"""The motion of the hinge P on the plane, period by period (the paper's open problem).

Everything over one period depends only on the speed u_n = v1(nT) at its start: in the frame
turned by the heading psi_n = psi(nT), z = x + i y moves by F(u_n) (``PeriodMap.displacement``)
and the heading advances by u_n K1(T) + K2(T).  So, exactly,

    z_{n+1} = z_n + exp(i psi_n) F(u_n),      psi_{n+1} = psi_n + u_n K1(T) + K2(T).

Viscous friction: the periodic regime.  On the attractor u_n = Q0 for all n, so each period is
the same rigid motion, a rotation by dpsi = Q0 K1(T) + K2(T) composed with the translation
d = F(Q0) (in the body frame at phase 0).  Then z_n = d (1 - e^{i n dpsi}) / (1 - e^{i dpsi}):
the period-start points lie on the circle of centre c = d / (1 - e^{i dpsi}) (for a start at
the origin with psi = 0) and radius |c| = |d| / (2 |sin(dpsi/2)|), or on a straight line with
drift d per period when dpsi = 0 (mod 2 pi).

No friction: turning.  u_n = v1_0 + n gamma grows linearly (gamma = Ib(T), Proposition 1) and
psi_n = Theta(u_n) with Theta quadratic in u (linear when K1(T) = 0, i.e. <G1> = 0).  So the
displacement of period n in the fixed frame is H(u_n) = exp(i Theta(u_n)) F(u_n): a function
of the speed alone.  A *turn* is a sign change of the per-period displacement projected on
the mean direction of motion (the principal axis of the displacements), timed by linear
interpolation between the period midpoints (n + 1/2) T.  Hence the turning law:

    turn speeds u*_j:  the zeros of p(u) = Re(H(u) e^{-i theta}),
    turn times:        t_j = T (1/2 + (u*_j - v1_0) / gamma).

Asymptotically (stationary phase; large u), F(u) is dominated by the instants where the
heading is stationary within the period, g = -sin(phi)/S1 = 0, i.e. where the platforms are
aligned (sin phi = 0).  For a control with two such instants s_a, s_b per period (phi(t) =
alpha sin(Omega t) with 0 < |alpha| < pi) the two contributions have equal size and the
projection is proportional to sqrt(u) cos(Delta(u)/2) with

    Delta(u) = u (K1(s_b) - K1(s_a)) + (K2(s_b) - K2(s_a)) + (sigma_b - sigma_a) pi/4,

(sigma = sign of K1'' there; a stationary point at s = 0 counts with K2 = K2(T)/2, as it is
shared by the two ends of the period), so the turns happen when Delta(u) = pi mod 2 pi: the
turn speeds are asymptotically equally spaced by 2 pi / |K1(s_b) - K1(s_a)| -- the speed at
which the heading swing between the two aligned instants grows by 2 pi -- and the turn times
by T * 2 pi / (gamma |K1(s_b) - K1(s_a)|).  The turn speeds do not depend on v1_0 or psi_0.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..engines.periodic import DEFAULT_MAX_PERIODS, DEFAULT_MAX_WORK, check_periodic_budget
from ..errors import BudgetError, InvalidParameterError
from ..model import PANEL_NODES, PeriodMap, chebyshev_on_period
from ..model.turns import motion_axis, turn_times_from_positions, turns_of_displacements
from .viscous import ViscousAnalysis

__all__ = [
    "PeriodicMotion",
    "periodic_motion",
    "asymptotic_circle_centre",
    "heading_at_speed",
    "period_displacements",
    "motion_axis",
    "turn_times_from_positions",
    "turn_times",
    "predict_turn_times",
    "TurningLaw",
    "turning_law",
    "STRAIGHT_TOL",
]

#: |dpsi mod 2 pi| below which the periodic regime counts as straight drift
STRAIGHT_TOL = 1e-9
#: longest transient (in periods) that asymptotic_circle_centre follows by default
_MAX_TRANSIENT_PERIODS = 1_000_000
#: quadrature nodes evaluated at once by the per-period displacements (a memory budget)
_NODES_AT_ONCE = 1 << 20
#: tolerance of the per-period displacements (PeriodMap.displacement's default)
_DISPLACEMENT_TOL = 1e-13


def _displacements(pm: PeriodMap, u: np.ndarray) -> np.ndarray:
    """pm.displacement(u) in chunks of at most about _NODES_AT_ONCE quadrature nodes."""
    u = np.asarray(u, dtype=float)
    out = np.empty(u.size, complex)
    nodes = np.cumsum(pm.panel_count(np.abs(u), _DISPLACEMENT_TOL) * PANEL_NODES)
    start = 0
    while start < u.size:
        base = nodes[start - 1] if start else 0
        stop = max(start + 1, int(np.searchsorted(nodes, base + _NODES_AT_ONCE, side="right")))
        out[start:stop] = pm.displacement(u[start:stop])
        start = stop
    return out


def _wrap(angle: float) -> float:
    """angle mod 2 pi in (-pi, pi]."""
    return -((-angle + math.pi) % (2.0 * math.pi) - math.pi)


# --------------------------------------------------------------------------------------------
# Viscous friction: the rigid motion of one period on the attractor
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PeriodicMotion:
    """The rigid motion of one period on the attractor, started at phase 0, psi = x = y = 0.

    Attributes:
        rotation: dpsi = Q0 K1(T) + K2(T), the heading change over a period (not wrapped).
        translation: (dx, dy) = F(Q0), the displacement of P over the period.
        straight: True when dpsi = 0 mod 2 pi within the tolerance (straight drift).
        centre: centre (cx, cy) of the circle carrying the period-start points, or None.
        radius: its radius, or None for straight drift.
    """

    rotation: float
    translation: tuple[float, float]
    straight: bool
    centre: tuple[float, float] | None
    radius: float | None

    @property
    def drift_per_period(self) -> float:
        """``|d|``: the distance covered between period starts on a straight drift."""
        return math.hypot(*self.translation)


def periodic_motion(analysis: ViscousAnalysis, tol: float = STRAIGHT_TOL, *,
                    max_work: int = DEFAULT_MAX_WORK) -> PeriodicMotion:
    """The rigid displacement of one period on the attractor (see the module docstring).

    The quadrature of that period is refused above ``max_work`` work units.
    """
    pm = analysis.period_map
    T = pm.period
    q0 = analysis.v1_periodic_at_phase0
    check_periodic_budget(0, 1, pm, q0, _DISPLACEMENT_TOL, max_work)
    rotation = float(q0 * pm.K1(T) + pm.K2(T))
    d = complex(pm.displacement(q0)[0])
    if abs(_wrap(rotation)) <= tol:
        return PeriodicMotion(rotation, (d.real, d.imag), True, None, None)
    c = d / (1.0 - cmath.exp(1j * rotation))
    return PeriodicMotion(rotation, (d.real, d.imag), False, (c.real, c.imag), abs(c))


def asymptotic_circle_centre(analysis: ViscousAnalysis, v1_0: float = 0.0, psi_0: float = 0.0,
                             x_0: float = 0.0, y_0: float = 0.0,
                             tol: float = STRAIGHT_TOL, *,
                             max_periods: int = _MAX_TRANSIENT_PERIODS,
                             max_work: int = DEFAULT_MAX_WORK) -> tuple[float, float] | None:
    """Centre of the circle that the period-start points of a run approach (None if straight).

    The run is followed period by period with the exact map until u_n is on the attractor to
    round-off; from then on z_n + e^{i psi_n} c is constant.  A transient of more than
    ``max_periods`` periods, or of quadratures above ``max_work`` work units
    (:func:`~rollerracer.engines.periodic.check_periodic_budget`), is refused before it starts.
    """
    motion = periodic_motion(analysis, tol, max_work=max_work)
    if motion.straight:
        return None
    pm = analysis.period_map
    T = pm.period
    q0 = analysis.v1_periodic_at_phase0
    mu = analysis.floquet_multiplier
    gap = abs(v1_0 - q0)
    scale = max(abs(q0), 1.0)
    # periods until mu^n gap is below round-off of the speed (then the run is on the attractor)
    L = pm.log_multiplier  # log mu < 0 (mu itself may round to 1 or to 0)
    periods = 0.0 if gap <= 1e-16 * scale else \
        math.log(1e-16 * scale / gap) / L if L < 0 else math.inf
    if not periods <= max_periods:
        raise BudgetError(
            f"the transient lasts {periods:.3g} periods (multiplier {mu:.6g}, log "
            f"{L:.3g}); more than max_periods={max_periods} are not followed: raise "
            "max_periods",
            "max_periods",
        )
    n_total = max(0, math.ceil(periods))
    if n_total:
        check_periodic_budget(n_total - 1, max_periods, pm, v1_0, _DISPLACEMENT_TOL, max_work)
    z, psi = complex(x_0, y_0), float(psi_0)
    K1T, K2T = float(pm.K1(T)), float(pm.K2(T))
    chunk = 2048
    for start in range(0, n_total, chunk):
        n = np.arange(start, min(start + chunk, n_total))
        u = pm.v1_at_period_starts(v1_0, n)
        steps = u * K1T + K2T
        heading = psi + np.concatenate([[0.0], np.cumsum(steps)])
        z += complex(np.sum(np.exp(1j * heading[:-1]) * _displacements(pm, u)))
        psi = float(heading[-1])
    c = complex(*motion.centre)
    centre = z + cmath.exp(1j * psi) * c
    return (centre.real, centre.imag)


# --------------------------------------------------------------------------------------------
# No friction: per-period displacements and turning
# --------------------------------------------------------------------------------------------
def heading_at_speed(pm: PeriodMap, u, v1_0: float = 0.0, psi_0: float = 0.0) -> np.ndarray:
    """Theta(u): psi at the start of the period whose start speed is u (frictionless).

    psi_n = psi_0 + n (v1_0 K1(T) + K2(T)) + K1(T) gamma n (n - 1)/2 with n = (u - v1_0)/gamma,
    continued to real n.
    """
    T = pm.period
    gamma = pm.forcing_gain
    n = (np.asarray(u, dtype=float) - v1_0) / gamma
    kappa, k2 = float(pm.K1(T)), float(pm.K2(T))
    return psi_0 + n * (v1_0 * kappa + k2) + kappa * gamma * n * (n - 1.0) / 2.0


def _check_frictionless(pm: PeriodMap) -> None:
    if pm.model.params.has_friction:
        raise InvalidParameterError("turning is defined for the frictionless regime "
                                    "(k1 = k2 = 0); with friction see periodic_motion")
    if pm.forcing_gain == 0.0:
        raise InvalidParameterError("the speed does not grow (Ib(T) = 0): no turning law")


def _check_oscillating(pm: PeriodMap) -> None:
    T = pm.period
    scale = float(np.max(np.abs(pm.K1(np.linspace(0.0, T, 257)))))
    if abs(float(pm.K1(T))) > 1e-9 * max(scale, 1e-300):
        raise InvalidParameterError(
            f"the turning law needs <G1> = 0 (K1(T) = 0), got K1(T) = {float(pm.K1(T)):.6g}; "
            "use turn_times for the turns by the definition"
        )


def period_displacements(pm: PeriodMap, n_periods: int, v1_0: float = 0.0,
                         psi_0: float = 0.0, *, max_periods: int = DEFAULT_MAX_PERIODS,
                         max_work: int = DEFAULT_MAX_WORK) -> np.ndarray:
    """exp(i psi_n) F(u_n), n = 0..n_periods-1: displacement of P over each period (complex).

    Refused before it starts (IntegrationError) above ``max_periods`` periods or ``max_work``
    work units of the quadratures (:func:`~rollerracer.engines.periodic.check_periodic_budget`).
    """
    if n_periods <= 0:
        return np.zeros(0, complex)
    check_periodic_budget(n_periods - 1, max_periods, pm, v1_0, _DISPLACEMENT_TOL, max_work)
    n = np.arange(int(n_periods))
    u = pm.v1_at_period_starts(v1_0, n)
    psi = pm.psi_at_period_starts(v1_0, psi_0, int(n_periods))[:-1]
    return np.exp(1j * psi) * _displacements(pm, u)


def turn_times(pm: PeriodMap, t_end: float, v1_0: float = 0.0, psi_0: float = 0.0,
               axis: float | None = None) -> np.ndarray:
    """Turn times up to t_end by the definition, from the exact per-period displacements.

    Uses the complete periods in [0, t_end]; costs one quadrature per period, no integration.
    """
    _check_frictionless(pm)
    n_periods = int(math.floor(t_end / pm.period + 1e-12))
    D = period_displacements(pm, n_periods, v1_0, psi_0)
    return turns_of_displacements(D, pm.period, axis)


def predict_turn_times(pm: PeriodMap, t_end: float, v1_0: float = 0.0, psi_0: float = 0.0,
                       axis: float | None = None) -> np.ndarray:
    """Turn times from the turning law: t_j = T (1/2 + (u*_j - v1_0)/gamma).

    u*_j are the zeros of p(u) = Re(exp(i Theta(u)) F(u) e^{-i axis}), a function of the
    speed alone, located by Brent's method between the period-start speeds; no integration
    of the motion over [0, t_end].

    Raises:
        InvalidParameterError: friction, or <G1> != 0.  Then the heading advances by
            u K1(T) + K2(T) per period, a growing angle: the projections of consecutive
            periods are no samples of a slowly varying function, the turns of the definition
            (:func:`turn_times`, one every few periods) are set by that aliasing, and the law
            does not apply.
    """
    _check_frictionless(pm)
    _check_oscillating(pm)
    T = pm.period
    gamma = pm.forcing_gain
    n_periods = int(math.floor(t_end / T + 1e-12))
    if n_periods < 2:
        return np.zeros(0)
    check_periodic_budget(n_periods - 1, DEFAULT_MAX_PERIODS, pm, v1_0, _DISPLACEMENT_TOL,
                          DEFAULT_MAX_WORK)
    u_grid = pm.v1_at_period_starts(v1_0, np.arange(n_periods))
    H = np.exp(1j * heading_at_speed(pm, u_grid, v1_0, psi_0)) * _displacements(pm, u_grid)
    theta = motion_axis(H) if axis is None else axis
    rot = cmath.exp(-1j * theta)

    def p(u: float) -> float:
        h = cmath.exp(1j * float(heading_at_speed(pm, u, v1_0, psi_0))) * complex(
            pm.displacement(u)[0])
        return (h * rot).real

    values = (H * rot).real
    i = np.flatnonzero(np.signbit(values[:-1]) != np.signbit(values[1:]))
    speeds = [brentq(p, u_grid[j], u_grid[j + 1], xtol=1e-13, rtol=1e-14) for j in i]
    return T * (0.5 + (np.asarray(speeds) - v1_0) / gamma)


# --------------------------------------------------------------------------------------------
# The asymptotic law (stationary phase)
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Instant:
    """Taylor data of the heading and of the amplitude at an aligned instant (sin phi = 0).

    f = K1 and its first four derivatives at the instant; a0 = A0 and its first two
    derivatives, A0 = E (1 - i c1 g) e^{i K2}; a1 = A1 = (E Ib (1 - i c1 g) - i c1 h) e^{i K2},
    so that the integrand of F(u) is e^{i u K1} (u A0 + A1).
    """

    s: float
    f: tuple[float, ...]
    a0: tuple[complex, ...]
    a1: complex

    @property
    def sigma(self) -> float:
        return math.copysign(1.0, self.f[2])

    def full(self, v: float, order: int) -> complex:
        """The stationary-phase contribution of a full stationary point at speed v.

        int G e^{i v K1} ~ sqrt(2 pi/(v |f2|)) e^{i(v f0 + sigma pi/4)} [G0 + (i/(v f2))
        (G2/2 - G1 f3/(2 f2) - G0 f4/(8 f2) + 5 G0 f3^2/(24 f2^2))], with G = v A0 + A1
        (the correction kept to O(1): the terms of A0 only).
        """
        f0, _, f2, f3, f4 = self.f
        g0, g1, g2 = self.a0
        amp = v * g0
        if order >= 2:
            amp += self.a1 + (1j / f2) * (g2 / 2 - g1 * f3 / (2 * f2) - g0 * f4 / (8 * f2)
                                          + 5 * g0 * f3**2 / (24 * f2**2))
        return (cmath.exp(1j * (v * f0 + self.sigma * math.pi / 4))
                * math.sqrt(2 * math.pi / (v * abs(f2))) * amp)

    def odd(self) -> complex:
        """The O(1) odd term of a half-range stationary point, int_0^inf (leading in v)."""
        _, _, f2, f3, _ = self.f
        g0, g1, _ = self.a0
        return 1j * (g1 / f2 - g0 * f3 / (3 * f2**2))


@dataclass(frozen=True)
class TurningLaw:
    """Large-speed asymptotics of the turns for a control with two aligned instants a period.

    Attributes:
        aligned_times: (s_a, s_b), the instants in [0, T) where sin(phi) = 0.
        swing: K1(s_b) - K1(s_a): the heading swing per unit speed between them.
        phase: the constant part of Delta(u) (see the module docstring).
        heading_gain: K2(T), the heading advance per period (K1(T) = 0).
        instants: the Taylor data of the two aligned instants (second-order law).
    """

    period: float
    gain: float
    aligned_times: tuple[float, float]
    swing: float
    phase: float
    heading_gain: float = 0.0
    instants: tuple[_Instant, ...] = ()

    @property
    def speed_spacing(self) -> float:
        """``2 pi / |swing|``: the asymptotic spacing of the turn speeds."""
        return 2.0 * math.pi / abs(self.swing)

    @property
    def time_spacing(self) -> float:
        """T speed_spacing / gamma: the asymptotic spacing of the turn times."""
        return self.period * self.speed_spacing / abs(self.gain)

    def displacement(self, u: float, order: int = 2) -> complex:
        """Stationary-phase approximation of F(u) (order 1: leading term; 2: with O(1)).

        An instant at s = 0 is shared by both ends of the period: its right half belongs to
        the speed u, its left half to the speed u + gamma and the heading offset K2(T).
        """
        total = 0j
        shift = cmath.exp(1j * self.heading_gain)
        for inst in self.instants:
            if inst.s == 0.0:
                total += 0.5 * (inst.full(u, order) + shift * inst.full(u + self.gain, order))
                if order >= 2:
                    total += inst.odd() * (1.0 - shift)
            else:
                total += inst.full(u, order)
        return total

    def turn_speeds(self, u_max: float, u_min: float = 0.0) -> np.ndarray:
        """Leading-order turn speeds in (u_min, u_max]: the u with Delta(u) = pi mod 2 pi."""
        lo, hi = sorted((self.swing * u_min + self.phase, self.swing * u_max + self.phase))
        m = np.arange(math.ceil((lo - math.pi) / (2 * math.pi)),
                      math.floor((hi - math.pi) / (2 * math.pi)) + 1)
        u = ((2 * m + 1) * math.pi - self.phase) / self.swing
        return np.sort(u[(u > u_min) & (u <= u_max)])

    def turn_times(self, t_end: float, v1_0: float = 0.0, order: int = 1) -> np.ndarray:
        """Asymptotic turn times up to t_end for a run started with v1 = v1_0.

        order 1: the closed form Delta(u) = pi mod 2 pi.  order 2: the zeros of the
        projection of e^{i u K2(T)/gamma} F_as(u) (two-term stationary phase) on its
        principal axis over the period-start speeds u >= speed_spacing / 4 (below, the
        heading swing is too small for the expansion), located by Brent's method.
        """
        if order not in (1, 2):
            raise InvalidParameterError(f"order must be 1 or 2, got {order!r}")
        T = self.period
        if order == 1:
            u_max = v1_0 + self.gain * (t_end / T - 0.5)
            u = self.turn_speeds(u_max, v1_0)
        else:
            u = self._turn_speeds_order2(t_end, v1_0)
        return T * (0.5 + (np.asarray(u, dtype=float) - v1_0) / self.gain)

    def _turn_speeds_order2(self, t_end: float, v1_0: float) -> np.ndarray:
        T = self.period
        n_periods = int(math.floor(t_end / T + 1e-12))
        u_grid = v1_0 + self.gain * np.arange(n_periods)
        # the expansion needs a heading swing u |swing| of order pi: start a quarter spacing up
        u_grid = u_grid[u_grid >= 0.25 * self.speed_spacing]
        if u_grid.size < 2:
            return np.zeros(0)

        def h(u: float) -> complex:
            return cmath.exp(1j * u * self.heading_gain / self.gain) * self.displacement(u)

        H = np.array([h(u) for u in u_grid])
        rot = cmath.exp(-1j * motion_axis(H))
        values = (H * rot).real
        i = np.flatnonzero(np.signbit(values[:-1]) != np.signbit(values[1:]))
        return np.array([brentq(lambda u: (h(u) * rot).real, u_grid[j], u_grid[j + 1],
                                xtol=1e-12) for j in i])


def turning_law(pm: PeriodMap) -> TurningLaw:
    """The stationary-phase turning law of a frictionless run with <G1> = 0.

    Raises:
        InvalidParameterError: friction, K1(T) != 0 (<G1> != 0), or not exactly two instants
            of sin(phi) = 0 per period (the heading then has no two stationary instants).
    """
    _check_frictionless(pm)
    _check_oscillating(pm)
    T = pm.period
    control = pm.control
    s = np.linspace(0.0, T, 4097)
    f = np.sin(control.phi(s))
    zeros = []
    if f[0] == 0.0:
        zeros.append(0.0)
    for i in np.flatnonzero(np.signbit(f[:-1]) != np.signbit(f[1:])):
        if f[i] == 0.0 or f[i + 1] == 0.0:
            continue
        zeros.append(brentq(lambda x: float(np.sin(control.phi(x))), s[i], s[i + 1],
                            xtol=1e-14))
    zeros = sorted({0.0 if abs(z) < 1e-12 or abs(z - T) < 1e-12 else z for z in zeros})
    if len(zeros) != 2:
        raise InvalidParameterError(
            f"the asymptotic turning law needs two instants with sin(phi) = 0 per period, "
            f"found {len(zeros)}"
        )
    K2T = float(pm.K2(T))
    c1 = pm.model.params.c1

    def k2_at(z: float) -> float:
        return 0.5 * K2T if z == 0.0 else float(pm.K2(z))

    def A0(x):
        return np.exp(pm.Ia(x)) * (1 - 1j * c1 * pm.g(x)) * np.exp(1j * pm.K2(x))

    def A1(x):
        E = np.exp(pm.Ia(x))
        return ((E * pm.Ib(x) * (1 - 1j * c1 * pm.g(x)) - 1j * c1 * pm.h(x))
                * np.exp(1j * pm.K2(x)))

    a0_re = chebyshev_on_period(lambda x: A0(x).real, T)
    a0_im = chebyshev_on_period(lambda x: A0(x).imag, T)
    instants = []
    for z in zeros:
        f_local = tuple(float(pm.K1.deriv(k)(z)) if k else float(pm.K1(z)) for k in range(5))
        a0 = tuple(complex((a0_re.deriv(k) if k else a0_re)(z),
                           (a0_im.deriv(k) if k else a0_im)(z)) for k in range(3))
        instants.append(_Instant(z, f_local, a0, complex(A1(z))))
    sa, sb = zeros
    swing = float(pm.K1(sb) - pm.K1(sa))
    phase = k2_at(sb) - k2_at(sa) + (instants[1].sigma - instants[0].sigma) * math.pi / 4.0
    return TurningLaw(T, pm.forcing_gain, (sa, sb), swing, phase, K2T, tuple(instants))
