"""Section 4 of the paper made computable: viscous friction and the periodic attractor.

With friction (k1 > 0 or k2 > 0) the paper writes (2.6) as

    v1' = -Phi(t) v1 + Psi(t),      Phi = C - A,      Psi = D - B,

both T-periodic, and int_0^T Phi = int_0^T C > 0 (int A = 0 over a period, C > 0).

Integrating factor.  The paper's P(t) = exp(+int_0^t Phi) (the same sign convention as
section 3, where Phi = -A) is not periodic: P(t + T) = P(T) P(t), P(T) > 1.  The Floquet
multiplier of the linear equation, the factor by which any difference of two solutions
shrinks over a period, is its inverse:

    mu = exp(-int_0^T Phi) = 1 / P(T) < 1.

Periodic solution.  (P v1)' = P Psi, so v1(t) = (v1(0) + int_0^t Psi P) / P(t).  The solution
with v1(T) = v1(0) = Q0 has Q0 (P(T) - 1) = int_0^T Psi P, hence

    Q(t) = (1/P(t)) [ (1/(P(T) - 1)) int_0^T Psi P  +  int_0^t Psi P ],

with a PLUS before the second integral; (4.1) as printed has a minus, and then Q(T) != Q(0).
Every solution is v1 = Q + (v1(0) - Q0) / P(t) (the printed "x(t) = c/P + Q" is this v1), so
|v1(t) - Q(t)| = |v1(0) - Q0| E(t) with E = 1/P = E(s) mu^n at t = nT + s.

In terms of the period map (E = exp(int (A - C)) = 1/P, Ib(s) = int_0^s Psi P):
Q0 = mu Ib(T) / (1 - mu) and Q(s) = E(s) (Q0 + Ib(s)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial import Chebyshev
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from ..control import Control
from ..errors import InvalidParameterError
from ..model import Model, PeriodMap, chebyshev_on_period, period_map
from ..params import ReducedParams

__all__ = ["ViscousAnalysis", "viscous", "Phi", "Psi"]


def Phi(model: Model, control: Control, t: ArrayLike) -> np.ndarray:
    """Phi(t) = C - A of v1' = -Phi v1 + Psi."""
    c = model.coefficients(control.phi(t), control.dphi(t), control.ddphi(t))
    return c.C - c.A


def Psi(model: Model, control: Control, t: ArrayLike) -> np.ndarray:
    """Psi(t) = D - B of v1' = -Phi v1 + Psi."""
    c = model.coefficients(control.phi(t), control.dphi(t), control.ddphi(t))
    return c.D - c.B


@dataclass(frozen=True, eq=False)
class ViscousAnalysis:
    """Proposition 2: the periodic attractor Q of (2.6) with friction.

    Attributes:
        period_map: the spectral one-period solution (see :mod:`.period_map`).
        Q_series: Chebyshev interpolant of the periodic solution Q(s) on [0, T].
    """

    period_map: PeriodMap
    Q_series: Chebyshev
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def period(self) -> float:
        return self.period_map.period

    @property
    def integral_Phi(self) -> float:
        """int_0^T Phi dt (> 0)."""
        return -self.period_map.log_multiplier

    @property
    def floquet_multiplier(self) -> float:
        """mu = exp(-int_0^T Phi) = 1/P(T) in (0, 1)."""
        return math.exp(-self.integral_Phi)

    @property
    def P_T(self) -> float:
        """The paper's P(T) = exp(int_0^T Phi) > 1."""
        return math.exp(self.integral_Phi)

    @property
    def v1_periodic_at_phase0(self) -> float:
        """Q(0) = Q(T): the speed on the attractor at the period starts."""
        pm = self.period_map
        # Q0 = mu Ib(T) / (1 - mu) = Ib(T) / (P(T) - 1), written without cancellation
        return pm.forcing_gain / math.expm1(self.integral_Phi)

    def Q(self, t: ArrayLike) -> np.ndarray:
        """The periodic solution Q(t) at any t >= 0."""
        _, s = self.period_map.split_time(t)
        return self.Q_series(s)

    def _extrema(self) -> tuple[float, float]:
        """(min, max) of Q: the zeros of Q' bracketed on a grid of 8 points per degree and
        refined by Brent's method (O(degree^2) work; companion-matrix roots cost degree^3)."""
        if "extrema" not in self._cache:
            d = self.Q_series.deriv()
            s = np.linspace(0.0, self.period, 8 * max(self.Q_series.degree(), 32) + 1)
            slope = d(s)
            i = np.flatnonzero(np.signbit(slope[:-1]) != np.signbit(slope[1:]))
            roots = [brentq(d, s[j], s[j + 1], xtol=1e-14 * self.period) for j in i]
            values = self.Q_series(np.concatenate([s, roots]))
            self._cache["extrema"] = (float(values.min()), float(values.max()))
        return self._cache["extrema"]

    @property
    def v1_mean(self) -> float:
        """The mean of Q over a period."""
        return float(self.Q_series.integ(lbnd=0.0)(self.period)) / self.period

    @property
    def v1_min(self) -> float:
        return self._extrema()[0]

    @property
    def v1_max(self) -> float:
        return self._extrema()[1]

    def deviation(self, t: ArrayLike, v1_0: float = 0.0) -> np.ndarray:
        """v1(t) - Q(t) = (v1_0 - Q0) E(t) for the solution with v1(0) = v1_0."""
        pm = self.period_map
        n, s = pm.split_time(t)
        return ((v1_0 - self.v1_periodic_at_phase0) * np.exp(pm.Ia(s))
                * np.exp(n * pm.log_multiplier))

    def convergence_time(self, v1_0: float = 0.0, tol: float = 1e-8) -> float:
        """The time after which ``|v1(t) - Q(t)| <= tol`` for ever (0 if it holds from the start).

        ``|v1 - Q| = |v1_0 - Q0| E(s) mu^n`` is not monotone within a period, so this is the
        last time the envelope ``sup_{tau >= t} |v1(tau) - Q(tau)|`` equals ``tol``.
        """
        if not tol > 0:
            raise InvalidParameterError(f"tol must be > 0, got {tol!r}")
        pm = self.period_map
        T = self.period
        gap = abs(v1_0 - self.v1_periodic_at_phase0)
        s = np.linspace(0.0, T, 2049)
        log_E = pm.Ia(s)
        log_E_max = float(log_E.max())
        L = pm.log_multiplier  # < 0
        if gap == 0.0 or math.log(gap) + log_E_max <= math.log(tol):
            return 0.0
        # smallest n with gap * mu^n * max E <= tol: the whole of period n and later is fine
        n = math.ceil((math.log(tol) - math.log(gap) - log_E_max) / L)
        n = max(n, 1)
        # inside period n - 1: the last s where gap mu^(n-1) E(s) crosses tol from above
        level = math.log(tol) - math.log(gap) - (n - 1) * L
        above = np.flatnonzero(log_E > level)
        if above.size == 0:  # round-off at the boundary
            return (n - 1) * T
        i = int(above[-1])
        if i == len(s) - 1:
            return n * T
        root = brentq(lambda x: float(pm.Ia(x)) - level, s[i], s[i + 1], xtol=1e-14)
        return (n - 1) * T + root


def viscous(model: Model | ReducedParams, control: Control, *,
            pm: PeriodMap | None = None) -> ViscousAnalysis:
    """Analyse the viscous regime (k1 > 0 or k2 > 0) of a model under a periodic control.

    Raises:
        InvalidParameterError: the parameters have no friction (use
            :func:`.frictionless.frictionless`).
    """
    if isinstance(model, ReducedParams):
        model = Model(model)
    if not model.params.has_friction:
        raise InvalidParameterError(
            "the viscous analysis needs k1 > 0 or k2 > 0, got k1 = k2 = 0 "
            "(use the frictionless analysis)"
        )
    if pm is None:
        pm = period_map(model, control)
    if not pm.log_multiplier < 0:
        raise InvalidParameterError(
            f"int_0^T Phi must be > 0 with friction, got {-pm.log_multiplier!r}"
        )
    q0 = pm.forcing_gain / math.expm1(-pm.log_multiplier)
    series = chebyshev_on_period(lambda s: np.exp(pm.Ia(s)) * (q0 + pm.Ib(s)), pm.period)
    return ViscousAnalysis(pm, series)
