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

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.polynomial import Chebyshev

from ..control import Control
from ..errors import InvalidParameterError, RollerRacerError
from ..numerics import (
    BoundedCache,
    first_kind_coefficients,
    first_kind_points,
    gauss_legendre,
    gauss_legendre_on,
    interpolants,
    series_values,
    vandermonde,
)
from . import kinematics
from .model import Model

__all__ = ["PeriodMap", "period_map", "PANEL_NODES", "panel_kappa", "phase_limit",
           "chebyshev_on_period", "chebyshev_many_on_period", "MAX_DEGREE"]

#: the largest Chebyshev degree of a one-period interpolant (the work budget of the period map)
MAX_DEGREE = 4096

#: Gauss-Legendre nodes per panel of the composite rule for the oscillatory integrals
PANEL_NODES = 24
#: fraction of the largest admissible panel phase actually used (margin for the non-linear phase)
_PANEL_SAFETY = 0.75


def panel_kappa(tol: float) -> float:
    """Largest kappa with 24-point Gauss-Legendre exact to ``tol`` for exp(i kappa x) on [-1, 1].

    Measured: kappa = 27.4 (tol 1e-8), 23.2 (1e-11), 20.8 (1e-13); interpolated linearly in
    log10(tol) and clamped to [1e-14, 1e-6]. A panel of length h and phase rate Theta has
    kappa = Theta h / 2.
    """
    digits = min(max(-math.log10(tol), 6.0), 14.0)
    return 20.8 + 1.33 * (13.0 - digits)


#: largest kappa with n-point Gauss-Legendre exact to 1e-13 for exp(i kappa x) on [-1, 1]
#: (measured as for panel_kappa), for the partial panels of the output samples
_KAPPA_1E13 = {8: 2.05, 12: 5.6, 16: 10.1, 20: 15.3, 24: 20.8}


def phase_limit(tol: float, nodes: int = PANEL_NODES) -> float:
    """The phase kappa that a panel of ``nodes`` Gauss-Legendre points may carry at ``tol``.

    panel_kappa(tol) scaled by the measured ratio kappa_n / kappa_24 at 1e-13, times the
    safety factor of the composite rule.
    """
    return _PANEL_SAFETY * panel_kappa(tol) * _KAPPA_1E13[nodes] / _KAPPA_1E13[PANEL_NODES]


def _on_period(func, period: float, tol: float, max_degree: int) -> list[Chebyshev]:
    """numerics.interpolants of the functions ``func(t)`` returns on [0, period], with the
    period map's messages: an overflow is an InvalidParameterError, an unresolved function
    a RollerRacerError that names the degree budget."""
    try:
        return interpolants(lambda t: [np.asarray(v)[None] for v in func(t[0])],
                            [(0.0, period)], tol, max_degree=max_degree)[0]
    except InvalidParameterError as exc:
        raise InvalidParameterError(
            "the equations overflow over one period (a coefficient or the solution is not "
            f"finite: {exc}): the parameters or the control are too extreme for the period map"
        ) from None
    except RollerRacerError as exc:
        raise RollerRacerError(
            f"the coefficients over one period are not resolved ({exc}): the control varies "
            "too fast or S1 comes too close to zero"
        ) from None


def chebyshev_on_period(func: Callable[[np.ndarray], np.ndarray], period: float,
                        tol: float = 2e-14, max_degree: int = MAX_DEGREE) -> Chebyshev:
    """Chebyshev interpolant of ``func`` on [0, period] (:func:`numerics.interpolant`, the
    degree budget :data:`MAX_DEGREE`)."""
    return _on_period(lambda t: (func(t),), period, tol, max_degree)[0]


def chebyshev_many_on_period(func: Callable[[np.ndarray], tuple], count: int, period: float,
                             tol: float = 2e-14) -> list[Chebyshev]:
    """:func:`chebyshev_on_period` of ``count`` functions that ``func(t)`` evaluates together
    (their evaluations shared; each gets the series it would get alone)."""
    series = _on_period(func, period, tol, MAX_DEGREE)
    assert len(series) == count
    return series


#: how many panel counts keep their node tables (and their re-expanded series) per period map
PANEL_TABLES = 128
#: how many tolerances keep their calibrated minimum panel count per period map
TOLERANCE_TABLES = 16


class PanelData(NamedTuple):
    """The composite rule's nodes s and weights on [0, T], and E, Ib, K1, K2 at the nodes."""

    s: np.ndarray
    weights: np.ndarray
    E: np.ndarray
    Ib: np.ndarray
    K1: np.ndarray
    K2: np.ndarray


@dataclass(eq=False)
class _Tables:
    """The computed tables of one PeriodMap, one typed store per kind, each with its bound."""

    #: panel count -> the composite rule's node tables
    panels: BoundedCache[int, PanelData] = field(
        default_factory=lambda: BoundedCache(PANEL_TABLES))
    #: panel count -> Ia, Ib, K2 re-expanded on the panels (None: not worth it)
    local: BoundedCache[int, np.ndarray | None] = field(
        default_factory=lambda: BoundedCache(PANEL_TABLES))
    #: tolerance -> the panels that resolve the non-oscillatory part alone
    min_panels: BoundedCache[float, int] = field(
        default_factory=lambda: BoundedCache(TOLERANCE_TABLES))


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
    _tables: _Tables = field(default_factory=lambda: _Tables(), init=False, repr=False,
                             compare=False)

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

    # --- linear functionals of v1 over part of a period -----------------------------------------
    def primitive(self, p, q=None) -> tuple[Chebyshev, Chebyshev]:
        """(P, Q) with int_0^s (p v1 + q) = u P(s) + Q(s) for the solution with v1(0) = u.

        ``p`` and ``q`` are vectorised functions of t on [0, T] (``q`` may be None). Used for
        the heading (p = g, q = h gives K1, K2) and the wheel angles.
        """
        E = lambda t: np.exp(self.Ia(t))  # noqa: E731
        P = chebyshev_on_period(lambda t: p(t) * E(t), self.period).integ(lbnd=0.0)
        if q is None:
            Q = chebyshev_on_period(lambda t: p(t) * E(t) * self.Ib(t), self.period)
        else:
            Q = chebyshev_on_period(lambda t: p(t) * E(t) * self.Ib(t) + q(t), self.period)
        Q = Q.integ(lbnd=0.0)
        return P, Q

    # --- the planar motion over one period --------------------------------------------------
    #
    # The wheel-pair centre C1 = P + c1 tau1 moves along tau1 only (its knife edge), so with
    # w = z + c1 exp(i psi):  w' = exp(i psi) v1.  Over a period started with v1 = u, psi = 0,
    #
    #     W(u; a, b) = int_a^b exp(i (u K1 + K2)) E (u + Ib) ds,
    #
    # and the hinge moves by W(u; 0, s) - c1 (exp(i (u K1(s) + K2(s))) - 1). The integrand
    # oscillates with the phase rate |u K1' + K2'| <= |u| r1 + r2: composite Gauss-Legendre
    # with PANEL_NODES nodes on P equal panels, P chosen so that every panel sees at most a
    # phase kappa that 24 nodes integrate to the tolerance (see panel_kappa), plus the number
    # of panels that resolves the non-oscillatory part alone (calibrated once at u = 0).
    def phase_rates(self) -> tuple[float, float]:
        """(r1, r2): bounds of ``|K1'| = |g E|`` and ``|K2'| = |g E Ib + h|`` over a period."""
        return self._phase_rates

    @functools.cached_property
    def _phase_rates(self) -> tuple[float, float]:
        # K1' = g E and K2' = g E Ib + h are the series that K1, K2 integrate
        s = np.linspace(0.0, self.period, 4097)
        k1 = np.abs(self.K1.deriv()(s))
        k2 = np.abs(self.K2.deriv()(s))
        return 1.02 * float(k1.max()), 1.02 * float(k2.max())

    def panel_count(self, u, tol: float = 1e-13) -> np.ndarray:
        """Number of panels of the composite rule for periods started with v1 = u."""
        r1, r2 = self.phase_rates()
        kappa = _PANEL_SAFETY * panel_kappa(tol)
        need = np.ceil(self.period * (np.abs(np.asarray(u, dtype=float)) * r1 + r2) / (2 * kappa))
        # additive: with only a few panels the smooth factor and the phase share the nodes
        return (need + self._min_panels(tol)).astype(np.int64)

    def _min_panels(self, tol: float) -> int:
        """Panels that integrate the non-oscillatory part (u = 0) to ``tol`` (cached per tol)."""
        return self._tables.min_panels.get(float(tol), lambda: self._calibrate_panels(tol))

    def _calibrate_panels(self, tol: float) -> int:
        scale = self._abs_integral()
        reference = self.panel_integrals(np.zeros(1), 16).sum()
        panels = 1
        while panels < 16:
            value = self.panel_integrals(np.zeros(1), panels).sum()
            if abs(value - reference) <= tol * scale:
                break
            panels += 1
        return panels

    def _abs_integral(self) -> float:
        """int_0^T |E (u + Ib)| at u = 0 plus T (a scale for the absolute tolerance)."""
        s, w, E, Ib, _, _ = self._panel_data(16)
        return float(np.abs(E * Ib) @ w) + self.period

    def _panel_data(self, panels: int) -> PanelData:
        """Nodes, weights and E, Ib, K1, K2 at the nodes of the composite rule (cached: the
        last :data:`PANEL_TABLES` panel counts)."""
        return self._tables.panels.get(int(panels), lambda: self._compute_panel_data(panels))

    def _compute_panel_data(self, panels: int) -> PanelData:
        x, w = gauss_legendre(PANEL_NODES)
        h = self.period / panels
        left = h * np.arange(panels)
        s = (left[:, None] + 0.5 * h * (x[None, :] + 1.0)).ravel()
        weights = np.tile(0.5 * h * w, panels)
        Ia, Ib, K1, K2 = series_values((self.Ia, self.Ib, self.K1, self.K2), s)
        return PanelData(s, weights, np.exp(Ia), Ib, K1, K2)

    def panel_integrals(self, u, panels: int) -> np.ndarray:
        """W(u; panel) for each of ``panels`` equal panels of [0, T]: shape (len(u), panels)."""
        u = np.atleast_1d(np.asarray(u, dtype=float))
        _, w, E, Ib, K1, K2 = self._panel_data(panels)
        phase = u[:, None] * K1[None, :] + K2[None, :]
        f = np.exp(1j * phase) * (E[None, :] * (u[:, None] + Ib[None, :]) * w[None, :])
        return f.reshape(u.size, panels, PANEL_NODES).sum(axis=2)

    def segment_integrals(self, u, a, b, nodes: int = PANEL_NODES) -> np.ndarray:
        """W(u; a, b) with one ``nodes``-point Gauss-Legendre rule per element (short segments).

        The series are evaluated with their coefficients below 1e-16 of the largest dropped
        (round-off of the interpolation; a third fewer terms, a change below 1e-16 relative).
        """
        u, a, b = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (u, a, b))
        x, w = gauss_legendre(nodes)
        half = 0.5 * (b - a)
        s = a[:, None] + half[:, None] * (x[None, :] + 1.0)
        Ia, Ib, K1, K2 = self._short_series()
        E, Ib, K1, K2 = np.exp(Ia(s)), Ib(s), K1(s), K2(s)
        f = np.exp(1j * (u[:, None] * K1 + K2)) * E * (u[:, None] + Ib)
        return (f @ w) * half

    def _short_series(self) -> tuple[Chebyshev, ...]:
        """Ia, Ib, K1, K2 without their coefficients below 1e-16 of the largest (cached)."""
        return self._short

    @functools.cached_property
    def _short(self) -> tuple[Chebyshev, ...]:
        return tuple(f.trim(1e-16 * float(np.max(np.abs(f.coef))))
                     for f in (self.Ia, self.Ib, self.K1, self.K2))

    def _local_series(self, panels: int) -> np.ndarray | None:
        """Ia, Ib, K2 re-expanded on each of ``panels`` equal panels (cached), or None.

        Shape (panels, 3, degree + 1): Chebyshev coefficients on each panel, up to the last
        one above 1e-14 of the largest coefficient of the function's series: half the
        tolerance that the series were interpolated to (chebyshev_on_period), and above the
        noise that their own high coefficients (interpolation round-off, about 1e-15 of the
        largest) leave in the re-expansion. The factors E, u + Ib and exp(i K2) of the
        integrand carry such an error harmlessly (K1, which the speed multiplies, is not
        re-expanded). None where the panels are too long for the re-expansion to pay (a
        degree above 40).
        """
        return self._tables.local.get(int(panels), lambda: self._re_expand(panels))

    def _re_expand(self, panels: int) -> np.ndarray | None:
        Ia, Ib, _, K2 = self._short_series()
        funcs = (Ia, Ib, K2)
        scale = np.array([np.max(np.abs(f.coef)) for f in funcs])[:, None, None]
        n = 49
        x = first_kind_points(n)
        h = self.period / panels
        points = (h * (np.arange(panels)[:, None] + 0.5 * (x[None, :] + 1.0))).ravel()
        values = series_values(funcs, points).reshape(3, panels, n)
        coef = first_kind_coefficients(values)  # (3, panels, n)
        big = np.flatnonzero(np.max(np.abs(coef) / scale, axis=(0, 1)) > 1e-14)
        degree = int(big[-1]) if big.size else 0
        if degree > 40:
            return None
        return np.ascontiguousarray(coef[..., : degree + 1].transpose(1, 0, 2))

    def panel_segment_integrals(self, u, lo, hi, panel, panels: int, nodes) -> np.ndarray:
        """W(u; lo, hi) for segments inside panel ``panel`` of the ``panels`` equal panels.

        One Gauss-Legendre rule of ``nodes[i]`` nodes on segment i (all arrays of one length):
        what :meth:`segment_integrals` gives, with Ia, Ib, K2 from their re-expansions on the
        panels (:meth:`_local_series`: a third of the Chebyshev terms) and K1, whose error the
        speed multiplies, from the period map's own series.
        """
        u, lo, hi = (np.asarray(v, dtype=float) for v in (u, lo, hi))
        panel, nodes = np.asarray(panel, dtype=np.int64), np.asarray(nodes, dtype=np.int64)
        # the re-expansion costs 3 x 49 values a panel: worth it for enough nodes only
        local = self._local_series(panels) if np.sum(nodes) > 100 * panels else None
        h = self.period / panels
        series = self._short_series()
        out = np.empty(u.size, complex)
        order = np.lexsort((panel, nodes))
        counts = np.bincount(nodes[order])
        start = 0
        for n in np.flatnonzero(counts):
            k = order[start : start + counts[n]]
            start += counts[n]
            x, w = gauss_legendre(int(n))
            half = 0.5 * (hi[k] - lo[k])
            s = lo[k, None] + half[:, None] * (x[None, :] + 1.0)  # (segments, n)
            if local is None:
                Ia, Ib, K2 = (series[i](s) for i in (0, 1, 3))
            else:
                Ia, Ib, K2 = _panel_values(local, panel[k], h, s)
            uk = u[k, None]
            f = np.exp(1j * (uk * series[2](s) + K2)) * np.exp(Ia) * (uk + Ib)
            out[k] = (f @ w) * half
        return out

    def c1_displacement(self, u, s=None, tol: float = 1e-13) -> np.ndarray:
        """W(u; 0, s): displacement of C1 over [0, s] of a period started with v1 = u, psi = 0.

        ``s`` defaults to T (the whole period); u and s broadcast. Composite Gauss-Legendre
        with the panel count of :meth:`panel_count`; the last, partial panel gets its own rule.
        """
        u = np.asarray(u, dtype=float)
        s = np.asarray(self.period if s is None else s, dtype=float)
        u, s = np.broadcast_arrays(u, s)
        shape = u.shape
        u, s = u.ravel(), np.clip(s.ravel(), 0.0, self.period)
        out = np.zeros(u.size, dtype=complex)
        counts = self.panel_count(u, tol)
        for panels in np.unique(counts):
            idx = np.flatnonzero(counts == panels)
            h = self.period / panels
            full = np.minimum(np.floor(s[idx] / h), panels).astype(np.int64)
            cum = np.concatenate(
                [np.zeros((idx.size, 1), complex),
                 np.cumsum(self.panel_integrals(u[idx], int(panels)), axis=1)], axis=1)
            out[idx] = cum[np.arange(idx.size), full]
            part = full < panels
            if part.any():
                j = idx[part]
                out[j] += self.segment_integrals(u[j], full[part] * h, s[j])
        return out.reshape(shape)

    def displacement(
        self, u, nodes: int | None = None, *, s=None, tol: float = 1e-13
    ) -> np.ndarray:
        """F(u): complex displacement of P over one period started with v1 = u, psi = 0.

        Vectorised over u. By default the composite rule of :meth:`c1_displacement` with the
        tolerance ``tol`` (relative to the integral of the modulus of the integrand); ``s``
        (broadcast with u) gives the displacement over [0, s] instead of [0, T]. With
        ``nodes``, one Gauss-Legendre rule with that many nodes on [0, T] (the original rule;
        ``s`` is then not allowed).
        """
        c1 = self.model.params.c1
        if nodes is None:
            u = np.asarray(u, dtype=float)
            s_arr = np.asarray(self.period if s is None else s, dtype=float)
            u, s_arr = np.broadcast_arrays(np.atleast_1d(u), s_arr)
            turn = np.exp(1j * (u * self.K1(s_arr) + self.K2(s_arr)))
            return self.c1_displacement(u, s_arr, tol) - c1 * (turn - 1.0)
        if s is not None:
            raise RollerRacerError("give nodes or s to displacement, not both")
        u = np.atleast_1d(np.asarray(u, dtype=float))
        s, w = gauss_legendre_on(nodes, 0.0, self.period)
        E, Ib, K1, K2 = np.exp(self.Ia(s)), self.Ib(s), self.K1(s), self.K2(s)
        g, h = self.g(s), self.h(s)
        v1 = E[None, :] * (u[:, None] + Ib[None, :])
        omega = g[None, :] * v1 + h[None, :]
        phase = u[:, None] * K1[None, :] + K2[None, :]
        integrand = np.exp(1j * phase) * (v1 - 1j * c1 * omega)
        return integrand @ w

    def _k1_spread(self) -> float:
        s = np.linspace(0.0, self.period, 257)
        k = self.K1(s)
        return float(k.max() - k.min())


def _panel_values(coef: np.ndarray, panel: np.ndarray, h: float, s: np.ndarray):
    """The rows of ``coef`` (panels, functions, terms: Chebyshev series on the panels of
    width h) at the points s (one row of points per entry of ``panel``, sorted by panel)."""
    vander = vandermonde((s - h * (panel[:, None] + 0.5)) * (2.0 / h), coef.shape[2])
    values = np.empty((coef.shape[1], vander.shape[1]))
    width = s.shape[1]
    edges = np.flatnonzero(np.diff(panel)) + 1
    for a, b in zip(np.r_[0, edges], np.r_[edges, panel.size], strict=True):
        values[:, a * width : b * width] = coef[panel[a]] @ vander[:, a * width : b * width]
    return values.reshape(coef.shape[1], *s.shape)


def period_map(model: Model, control: Control) -> PeriodMap:
    """Build the :class:`PeriodMap` of a model under a periodic control."""
    model.check_control(control)
    T = float(control.period)
    p = model.params

    def coefficients(t):
        # a = A - C, b = -B + D (one evaluation of the model) and g, h of omega = g v1 + h
        phi, dphi = control.phi(t), control.dphi(t)
        c = model.coefficients(phi, dphi, control.ddphi(t))
        return (c.A - c.C, -c.B + c.D, *kinematics.omega_rates(phi, dphi, p.c1, p.c2))

    a, b, g, h = chebyshev_many_on_period(coefficients, 4, T)
    Ia = a.integ(lbnd=0.0)
    Ib = chebyshev_on_period(lambda t: b(t) * np.exp(-Ia(t)), T).integ(lbnd=0.0)

    def rates(t):
        gE = g(t) * np.exp(Ia(t))
        return gE, gE * Ib(t) + h(t)

    K1, K2 = (f.integ(lbnd=0.0) for f in chebyshev_many_on_period(rates, 2, T))
    return PeriodMap(model, control, T, a, b, Ia, Ib, g, h, K1, K2)
