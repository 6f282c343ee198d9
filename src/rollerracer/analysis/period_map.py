"""The period map of the reduced system: everything over all time from one period.

The reduced equation (2.6) is linear with T-periodic coefficients,

    v1' = a(t) v1 + b(t),   a = A - C,   b = -B + D.

On one period we build Chebyshev interpolants (spectral accuracy; the coefficients of a
smooth control decay geometrically) and their exact antiderivatives:

    Ia(s) = int_0^s a,            E(s) = exp(Ia(s))   (fundamental solution, E(0) = 1)
    Ib(s) = int_0^s b exp(-Ia)

so that for t = nT + s, 0 <= s <= T, with u_n = v1(nT):

    v1(nT + s)  = E(s) (u_n + Ib(s)),          u_{n+1} = E(T) (u_n + Ib(T)).

The heading follows from omega = g(t) v1 + h(t), g = -sin(phi)/S1, h = -c2 phi'/S1:

    psi(nT + s) = psi_n + u_n K1(s) + K2(s),   K1 = int g E,   K2 = int (g E Ib + h),

and the motion of the hinge P over a period depends on u_n alone: in the frame turned by
psi_n, z = x + i y moves by F(u_n) = int_0^T exp(i (u K1 + K2)) (v1 - i c1 omega) ds.
E(T) is the Floquet multiplier of (2.6); it is 1 without friction (A = phi' Abar(phi)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Chebyshev
from numpy.polynomial.legendre import leggauss

from ..control import Control
from ..errors import RollerRacerError
from ..model import Model

__all__ = ["PeriodMap", "period_map"]

_MAX_DEGREE = 4096


def _interpolate(func, period: float, tol: float = 2e-14) -> Chebyshev:
    """Chebyshev interpolant of ``func`` on [0, period], degree doubled until converged.

    Converged means the last eight coefficients are below ``tol`` relative to the largest
    (the round-off plateau of double precision sits near 1e-16 times the scale).
    """
    degree = 32
    while True:
        series = Chebyshev.interpolate(func, degree, domain=[0.0, period])
        coef = np.abs(series.coef)
        scale = max(coef.max(), 1e-300)
        if coef[-8:].max() <= tol * scale or degree >= _MAX_DEGREE:
            if degree >= _MAX_DEGREE and coef[-8:].max() > 1e-10 * scale:
                raise RollerRacerError(
                    f"the coefficients over one period are not resolved by {degree} "
                    "Chebyshev terms (is the control smooth?)"
                )
            return series.trim(1e-17 * scale)
        degree *= 2


@dataclass(frozen=True, eq=False)
class PeriodMap:
    """Spectral one-period solution of (2.6) and of the heading; see the module docstring."""

    model: Model
    control: Control
    period: float
    a: Chebyshev
    b: Chebyshev
    Ia: Chebyshev
    Ib: Chebyshev
    g: Chebyshev
    h: Chebyshev
    K1: Chebyshev
    K2: Chebyshev

    # --- one-period constants ---------------------------------------------------------------
    @property
    def log_multiplier(self) -> float:
        """int_0^T (A - C) dt: 0 without friction, -int_0^T C dt < 0 with it."""
        return float(self.Ia(self.period))

    @property
    def multiplier(self) -> float:
        """Floquet multiplier E(T) = exp(int_0^T (A - C)) of the linear equation (2.6)."""
        return float(np.exp(self.log_multiplier))

    @property
    def forcing_gain(self) -> float:
        """Ib(T): without friction, the speed gained over every period divided by E(s)."""
        return float(self.Ib(self.period))

    # --- v1 and psi at any time -----------------------------------------------------------------
    def split_time(self, t) -> tuple[np.ndarray, np.ndarray]:
        """t = n T + s with integer n >= 0 and 0 <= s < T (vectorised)."""
        t = np.asarray(t, dtype=float)
        n = np.floor(t / self.period)
        s = t - n * self.period
        # guard against round-off putting s just below 0 or at T
        over = s >= self.period
        n = np.where(over, n + 1, n)
        s = np.where(over, s - self.period, s)
        return n.astype(np.int64), np.clip(s, 0.0, self.period)

    def v1_at_period_starts(self, v1_0: float, n) -> np.ndarray:
        """u_n = v1(nT) in closed form (geometric sum of the one-period map)."""
        n = np.asarray(n, dtype=float)
        L = self.log_multiplier
        gain = self.forcing_gain
        if abs(L) < 1e-13:
            # frictionless: E(T) = 1 up to round-off; u_n = v1_0 + n Ib(T) (with the O(L) term)
            return v1_0 + n * gain + L * n * (v1_0 + 0.5 * (n + 1) * gain)
        q = np.exp(L)
        # u_n = q^n v1_0 + Ib(T) q (q^n - 1)/(q - 1)
        return q**n * v1_0 + gain * q * np.expm1(n * L) / np.expm1(L)

    def v1(self, t, v1_0: float = 0.0) -> np.ndarray:
        """v1(t) for the solution with v1(0) = v1_0."""
        n, s = self.split_time(t)
        u = self.v1_at_period_starts(v1_0, n)
        return np.exp(self.Ia(s)) * (u + self.Ib(s))

    def psi_at_period_starts(self, v1_0: float, psi_0: float, n_max: int) -> np.ndarray:
        """psi(nT) for n = 0..n_max (cumulative sum of u_n K1(T) + K2(T))."""
        n = np.arange(n_max + 1)
        u = self.v1_at_period_starts(v1_0, n[:-1])
        steps = u * self.K1(self.period) + self.K2(self.period)
        return psi_0 + np.concatenate([[0.0], np.cumsum(steps)])

    def psi(self, t, v1_0: float = 0.0, psi_0: float = 0.0) -> np.ndarray:
        """psi(t) for the solution with v1(0) = v1_0, psi(0) = psi_0."""
        n, s = self.split_time(t)
        starts = self.psi_at_period_starts(v1_0, psi_0, int(n.max(initial=0)))
        u = self.v1_at_period_starts(v1_0, n)
        return starts[n] + u * self.K1(s) + self.K2(s)

    def omega(self, t, v1_0: float = 0.0) -> np.ndarray:
        """omega(t) = g v1 + h."""
        _, s = self.split_time(t)
        return self.g(s) * self.v1(t, v1_0) + self.h(s)

    # --- the planar motion over one period --------------------------------------------------
    def displacement(self, u, nodes: int | None = None) -> np.ndarray:
        """F(u): complex displacement of P over one period started with v1 = u, psi = 0.

        Gauss-Legendre quadrature whose node count grows with the phase range |u| (max K1 -
        min K1) so the oscillatory integrand stays resolved; vectorised over u.
        """
        u = np.atleast_1d(np.asarray(u, dtype=float))
        if nodes is None:
            spread = self._k1_spread()
            nodes = int(64 + 2.0 * np.max(np.abs(u)) * spread)
        x, w = leggauss(nodes)
        s = 0.5 * self.period * (x + 1.0)
        w = 0.5 * self.period * w
        E, Ib, K1, K2 = np.exp(self.Ia(s)), self.Ib(s), self.K1(s), self.K2(s)
        g, h = self.g(s), self.h(s)
        c1 = self.model.params.c1
        v1 = E[None, :] * (u[:, None] + Ib[None, :])
        omega = g[None, :] * v1 + h[None, :]
        phase = u[:, None] * K1[None, :] + K2[None, :]
        integrand = np.exp(1j * phase) * (v1 - 1j * c1 * omega)
        return integrand @ w

    def _k1_spread(self) -> float:
        s = np.linspace(0.0, self.period, 257)
        k = self.K1(s)
        return float(k.max() - k.min())


def period_map(model: Model, control: Control) -> PeriodMap:
    """Build the :class:`PeriodMap` of a model under a periodic control."""
    model.check_control(control)
    T = float(control.period)
    p = model.params

    def a_func(t):
        c = model.coefficients(control.phi(t), control.dphi(t), control.ddphi(t))
        return c.A - c.C

    def b_func(t):
        c = model.coefficients(control.phi(t), control.dphi(t), control.ddphi(t))
        return -c.B + c.D

    def g_func(t):
        phi = control.phi(t)
        return -np.sin(phi) / (p.c1 * np.cos(phi) + p.c2)

    def h_func(t):
        phi = control.phi(t)
        return -p.c2 * control.dphi(t) / (p.c1 * np.cos(phi) + p.c2)

    a = _interpolate(a_func, T)
    b = _interpolate(b_func, T)
    Ia = a.integ(lbnd=0.0)
    Ib = _interpolate(lambda t: b(t) * np.exp(-Ia(t)), T).integ(lbnd=0.0)
    g = _interpolate(g_func, T)
    h = _interpolate(h_func, T)
    K1 = _interpolate(lambda t: g(t) * np.exp(Ia(t)), T).integ(lbnd=0.0)
    K2 = _interpolate(lambda t: g(t) * np.exp(Ia(t)) * Ib(t) + h(t), T).integ(lbnd=0.0)
    return PeriodMap(model, control, T, a, b, Ia, Ib, g, h, K1, K2)
