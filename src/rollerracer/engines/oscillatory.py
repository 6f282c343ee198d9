"""Oscillatory quadrature of the planar motion: numerical steepest descent, cost independent of u.

Over a period started with v1 = u the wheel-pair centre C1 moves (in the frame turned by the
heading at the period start) by

    W(u; a, b) = int_a^b exp(i u K1(s)) (u A(s) + B(s)) ds,   A = E e^{i K2},  B = E Ib e^{i K2},

with the period map's K1, K2, Ia, Ib (E = e^{Ia}). The phase u K1 is stationary where K1' = g E
= 0, i.e. where sin(phi) = 0 (the aligned instants of the turning law). Between consecutive
critical points c_0 = 0 < c_1 < ... < c_m = T (the ends and the stationary points) K1 is
monotone, and since every function here is entire (polynomials and exponentials of them), the
integral over a piece [c_j, c_{j+1}] equals the difference of two integrals along the paths of
steepest descent that leave its ends,

    K1(h(t)) = K1(c) + i nu t^2,   t >= 0,   nu = sign(u),

on which exp(i u K1) = exp(i u K1(c)) exp(-|u| t^2) decays without oscillating (Huybrechs and
Vandewalle, SIAM J. Numer. Anal. 44 (2006) 1026). At a regular end h = c + i nu t^2/K1'(c) + ...;
at a stationary end h = c + t sqrt(2 i nu / K1''(c)) + ..., the root pointing into the piece.
So the whole period is

    W(u) = sum_c exp(i u K1(c)) M_c(u),   M_c(u) = int_0^inf e^{-|u| t^2} (u A(h) + B(h)) h'(t) dt
                                                    (right path minus left path at c),

where every M_c is a smooth, non-oscillating function of u: its leading term at a stationary
point is the stationary-phase term of the turning law (analysis/planar.py). The rule tabulates
u^(-1/2) M_c(u) on Chebyshev nodes in log u once per run (Gauss-Legendre in q = sqrt(|u|) t on
[0, sqrt(P)], P = 36: e^{-36} ~ 2e-16, with the path points found by Newton's method on local
Chebyshev series), so that each period costs one exponential and one short Chebyshev sum per
critical point, whatever u is.

Where it applies. The paths are followed into the complex plane only as far as |h - c| <= r
(r = a fraction of the local window): the Chebyshev series are evaluated off the real axis, and
their round-off grows there like eps^(1 - y/d) (d = the width of the strip of analyticity). The
truncation at t^2 = P/|u| needs |u| >= u_min = P / t_max^2; below, the composite Gauss-Legendre
rule of the period map is used (it is also cheaper there). Partial periods (the output samples)
add one path from the sample's time s, unless s is within a phase P_near of a critical point,
where two Gauss-Legendre panels on [c, s] are cheaper and exact.

Error estimate. Each tabulated function carries the size of its last Chebyshev coefficients;
:meth:`OscillatoryRule.check` compares the rule with the composite rule at a few speeds; the
engine uses the rule only where both are below its tolerance.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.polynomial import Chebyshev

from ..errors import RollerRacerError
from ..numerics import (
    first_kind_coefficients,
    first_kind_points,
    gauss_laguerre,
    gauss_legendre,
    gauss_legendre_on,
    interpolants,
    series_values,
    vandermonde,
)

__all__ = ["OscillatoryRule", "oscillatory_rule", "critical_points", "P_DECAY"]

#: the Laplace integrals are cut at |u| t^2 = P_DECAY (e^{-36} = 2.3e-16)
P_DECAY = 36.0
#: Gauss-Legendre nodes in q = sqrt(|u|) t on [0, sqrt(P_DECAY)] for the critical paths
_Q_NODES = 40
#: Gauss-Laguerre nodes in p = |u| tau (weight e^{-p}) for the path leaving an output sample
#: (exact for e^{-p} times polynomials of degree 23; the largest node is 37.1, the weight there
#: 8e-16; the integrand along the path is smooth: 12 and 16 nodes agree, a test checks), and
#: the number of windows (centres k T / n) the sample paths are computed in
_SAMPLE_NODES = 12
_SAMPLE_WINDOWS = 8
#: phase (radians) between a sample and its nearest critical point below which the sample's
#: partial piece is done by Gauss-Legendre on the real axis instead of a path
P_NEAR = 40.0
#: fraction of the window half-width that a path may reach
_REACH = 0.75
#: log-u panel length (factor 4 in u) and its Chebyshev degree
_LOG_PANEL = math.log(4.0)
_LOG_DEGREE = 24
#: degree budget of the interpolants on a window of the period
_WINDOW_DEGREE = 512


def _interpolate_many(func, domains: np.ndarray, trim: float = 1e-17,
                      degree: int = 32) -> list[list[Chebyshev]]:
    """Chebyshev interpolants of F functions on W windows of the period: ``[w][f]`` series.

    ``func(t)`` takes points of shape (W, n), row w in window w, and returns the values of
    shape (F, W, n). The period map's adaptive rule (:func:`numerics.interpolants`, the
    evaluations of a degree shared by all), with the degree budget :data:`_WINDOW_DEGREE` and
    a six-term tail (with the period map's eight terms the fig5 windows double their degree,
    34 -> 66 terms, and u_min, the speed from which the rule is used, doubles too:
    622 -> 1270).
    """
    return interpolants(func, domains, trim=trim, degree=degree, max_degree=_WINDOW_DEGREE,
                        tail_terms=6)


def critical_points(pm, tol: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """(c, stationary): 0, T and the zeros of K1' = g E in (0, T), sorted.

    ``stationary[j]`` says whether K1'(c_j) = 0 (an end can be stationary too). The zeros of
    g are its sign changes on a grid, refined by Newton's method, and the grid points where
    |g| has a local minimum below ``tol`` max|g| without a sign change (double zeros, which
    make the rule inapplicable).
    """
    T = pm.period
    s = np.linspace(0.0, T, 4097)
    g = pm.g(s)
    scale = float(np.max(np.abs(g)))
    small = tol * scale
    dg = pm.g.deriv()
    found = []
    for i in np.flatnonzero(np.signbit(g[:-1]) != np.signbit(g[1:])):
        x = s[i] - g[i] * (s[i + 1] - s[i]) / (g[i + 1] - g[i])
        for _ in range(4):
            x = float(np.clip(x - pm.g(x) / dg(x), s[i], s[i + 1]))
        found.append(x)
    a = np.abs(g)
    touch = np.flatnonzero((a[1:-1] <= a[:-2]) & (a[1:-1] <= a[2:]) & (a[1:-1] < small)
                           & (np.signbit(g[:-2]) == np.signbit(g[2:])))
    found += list(s[touch + 1])
    zeros = []
    for z in sorted(found):
        if not zeros or z - zeros[-1] > tol * T:
            zeros.append(z)
    inner = [z for z in zeros if tol * T < z < T * (1 - tol)]
    ends = (abs(g[0]) <= small or any(z <= tol * T for z in zeros),
            abs(g[-1]) <= small or any(z >= T * (1 - tol) for z in zeros))
    c = np.array([0.0, *inner, T])
    stationary = np.array([ends[0]] + [True] * len(inner) + [ends[1]])
    return c, stationary


@dataclass(frozen=True, eq=False)
class _Window:
    """K1, K1', K2, Ia, Ib as Chebyshev series on [centre - half, centre + half].

    Built from the periodic integrands a, b, g, h of the period map (wrapped into [0, T]) and
    integrated from the centre with the period map's values there, so that they agree with
    the period map on [0, T] and continue it beyond (for the complex paths near the ends).
    """

    centre: float
    half: float
    K1: Chebyshev
    K1prime: Chebyshev
    K2: Chebyshev
    Ia: Chebyshev
    Ib: Chebyshev

    def amplitudes(self, z):
        """(A, B) = (E e^{i K2}, E Ib e^{i K2}) at complex z."""
        A = np.exp(self.Ia(z) + 1j * self.K2(z))
        return A, A * self.Ib(z)

    @functools.cached_property
    def taylor(self) -> tuple[Chebyshev, ...]:
        """K1 and its first three derivatives as series (cached): the Taylor data at a point."""
        return (self.K1, self.K1prime, self.K1prime.deriv(), self.K1prime.deriv(2))


def _windows(pm, centres: np.ndarray, halves: np.ndarray) -> list[_Window]:
    """The windows (see :class:`_Window`) at the given centres and half-widths, built
    together: each is what it would be alone."""
    T = pm.period
    centres, halves = np.asarray(centres, dtype=float), np.asarray(halves, dtype=float)
    domains = np.stack([centres - halves, centres + halves], axis=1)

    def periodic(t):
        t = np.mod(t, T)
        return np.stack([pm.a(t), pm.b(t), pm.g(t), pm.h(t)])

    rows = _interpolate_many(periodic, domains)
    Ia = [a.integ(k=[float(pm.Ia(c))], lbnd=c) for (a, *_), c in zip(rows, centres, strict=True)]

    def each(func):
        return lambda t: np.stack([func(w, t[w]) for w in range(t.shape[0])], axis=1)

    Ib = [f.integ(k=[float(pm.Ib(c))], lbnd=c) for (f,), c in zip(_interpolate_many(
        each(lambda w, t: np.stack([rows[w][1](t) * np.exp(-Ia[w](t))])), domains), centres,
        strict=True)]

    def rates(w, t):
        gE = rows[w][2](t) * np.exp(Ia[w](t))
        return np.stack([gE, gE * Ib[w](t) + rows[w][3](t)])

    out = []
    for w, (K1prime, k2) in enumerate(_interpolate_many(each(rates), domains)):
        c = float(centres[w])
        out.append(_Window(c, float(halves[w]), K1prime.integ(k=[float(pm.K1(c))], lbnd=c),
                           K1prime, k2.integ(k=[float(pm.K2(c))], lbnd=c), Ia[w], Ib[w]))
    return out


def _newton(win: _Window, h, target, iterations: int = 3):
    """A few Newton steps on K1(h) = target (vectorised); returns h and the last |residual|."""
    for _ in range(iterations):
        r = win.K1(h) - target
        h = h - r / win.K1prime(h)
    return h, np.abs(win.K1(h) - target)


#: Gauss-Legendre nodes in theta for the Taylor remainders (exact for K1'' of degree <= 32)
_THETA = gauss_legendre_on(17, 0.0, 1.0)


class _Local:
    """K1(c + z) - K1(c) and K1'(c + z) without cancellation near a critical point c.

    Near a stationary point both vanish (to second and first order), and evaluating the
    series and subtracting loses all relative accuracy there: the path h = c + z(t) would be
    off by eps/(K1'' z) relative and h'(t) = 2 i nu t / K1'(h) with it. The Taylor formulas

        K1(c + z) - K1(c) = K1'(c) z + z^2 int_0^1 (1 - theta) K1''(c + theta z) dtheta,
        K1'(c + z)       = K1'(c)   + z   int_0^1 K1''(c + theta z) dtheta,

    with Gauss-Legendre in theta (exact for the polynomial K1'') keep it.
    """

    def __init__(self, win: _Window, c: float):
        self.win, self.c = win, c
        self.d2 = win.K1prime.deriv()
        self.m1 = float(win.K1prime(c))
        self.theta, self.w = _THETA

    def values(self, z):
        """(K1(c + z) - K1(c), K1'(c + z)) for complex z (any shape)."""
        z = np.asarray(z, dtype=complex)
        k2 = self.d2(self.c + self.theta * z[..., None])
        D = self.m1 * z + z * z * (k2 @ (self.w * (1.0 - self.theta)))
        d1 = self.m1 + z * (k2 @ self.w)
        return D, d1


def _start_guess(local: _Local, stationary: bool, side: int, nu: int, t):
    """Series reversion of K1(c + z) - K1(c) = i nu t^2 to third order (the Newton start)."""
    win, c = local.win, local.c
    m1 = local.m1
    m2 = float(local.d2(c)) / 2.0
    m3 = float(local.d2.deriv()(c)) / 6.0
    m4 = float(local.d2.deriv(2)(c)) / 24.0
    if stationary:
        alpha = complex(np.sqrt(1j * nu / m2 + 0j))
        if alpha.real * side < 0:
            alpha = -alpha
        r3, r4 = m3 / m2, m4 / m2
        b1 = -r3 * alpha / 2.0
        b2 = -(b1 * b1 + 3.0 * b1 * r3 * alpha + r4 * alpha**2) / 2.0
        return alpha * t * (1.0 + b1 * t + b2 * t * t), alpha
    y = 1j * nu * t * t
    z = y / m1 - m2 * y**2 / m1**3 + (2.0 * m2**2 - m1 * m3) * y**3 / m1**5
    del win
    return z, 1j * nu / m1


#: Chebyshev points in t on [0, t_max] where a critical path is computed, and the largest
#: relative size of the last coefficients of its interpolants that is accepted
_PATH_NODES = 48
_PATH_TAIL = 1e-13


@dataclass(eq=False)
class _Path:
    """A steepest-descent path from a critical point c, K1(c + z(t)) = K1(c) + i nu t^2.

    GA, GB: Chebyshev series in t on [0, t_max] of A(h) h'(t) and B(h) h'(t); tail: the size
    of their last coefficients relative to the largest (the interpolation error estimate).
    """

    c: float
    t_max: float
    GA: Chebyshev
    GB: Chebyshev
    tail: float


def _trace(win: _Window, c: float, stationary: bool, side: int, nu: int) -> _Path:
    """The path from c into the side ``side`` (+1 right, -1 left), out to |h - c| = reach."""
    local = _Local(win, c)
    reach = _REACH * win.half
    _, lead = _start_guess(local, stationary, side, nu, 1.0)
    t_max = reach / abs(lead) if stationary else math.sqrt(reach * abs(local.m1))
    n = _PATH_NODES
    x = first_kind_points(n)  # ascending, t = 0 excluded
    for _attempt in range(10):
        t = 0.5 * t_max * (x + 1.0)
        z, _ = _start_guess(local, stationary, side, nu, t)
        target = 1j * nu * t * t
        with np.errstate(all="ignore"):
            for _ in range(30):
                D, d1 = local.values(z)
                step = (D - target) / d1
                z = z - step
                if np.all(np.abs(step) <= 1e-15 * np.abs(z)):
                    break
            D, d1 = local.values(z)
        res = np.abs(D - target) / np.maximum(np.abs(target), 1e-300)
        ok = (np.all(np.isfinite(z)) and np.all(res <= 1e-12)
              and np.all(np.abs(z) <= 1.5 * reach))
        if ok:
            h = c + z
            dh = 2j * nu * t / d1
            A, B = win.amplitudes(h)
            GA = Chebyshev(first_kind_coefficients(A * dh), domain=[0.0, t_max])
            GB = Chebyshev(first_kind_coefficients(B * dh), domain=[0.0, t_max])
            tail = max(float(np.max(np.abs(G.coef[-6:])) / np.max(np.abs(G.coef)))
                       for G in (GA, GB))
            if tail <= _PATH_TAIL:
                return _Path(c, t_max, GA, GB, tail)
        t_max *= 0.7
    raise ValueError(f"steepest-descent path from {c} not traced")


class _LogTable(NamedTuple):
    """One log-u panel of the tables: its left end lo (in log|u|), the Chebyshev coefficients
    of its rows (rows, terms) and their tail (the relative size of the last three)."""

    lo: float
    coef: np.ndarray
    tail: float


@dataclass(eq=False)
class OscillatoryRule:
    """Numerical steepest descent for W(u) and W(u; 0, s) at |u| >= u_min (one sign of u).

    Built by :func:`oscillatory_rule`; see the module docstring.
    """

    pm: object
    nu: int
    c: np.ndarray
    stationary: np.ndarray
    windows: list
    right: list  # _Path leaving c_j to the right (None for c = T)
    left: list  # _Path leaving c_j to the left (None for c = 0)
    u_min: float
    #: log-panel k -> its table (built on demand: k grows with log |u|)
    _tables: dict[int, _LogTable] = field(default_factory=dict)
    #: k -> window k of the output samples (0 < k < _SAMPLE_WINDOWS)
    _sample_window_cache: dict[int, _Window] = field(default_factory=dict)
    fallbacks: int = 0

    def __post_init__(self):
        self.K1c = np.array([float(self.pm.K1(c)) for c in self.c])

    # --- the per-path Laplace integrals -----------------------------------------------------
    def _path_integrals(self, path: _Path, u: np.ndarray, nodes: int = _Q_NODES):
        """(int e^{-|u|t^2} A h' dt, int e^{-|u|t^2} B h' dt) for each u (|u| >= u_min)."""
        q, w = gauss_legendre_on(nodes, 0.0, math.sqrt(P_DECAY))
        w = w * np.exp(-q * q)
        root = np.sqrt(np.abs(u))[:, None]
        t = q[None, :] / root
        return path.GA(t) @ w / root[:, 0], path.GB(t) @ w / root[:, 0]

    def _critical_values(self, u: np.ndarray, nodes: int = _Q_NODES):
        """G_R, G_L: per critical point, the right/left path integrals of u A + B: (n_c, len(u))."""
        GR = np.zeros((self.c.size, u.size), complex)
        GL = np.zeros_like(GR)
        for j in range(self.c.size):
            for paths, out in ((self.right, GR), (self.left, GL)):
                if paths[j] is not None:
                    iA, iB = self._path_integrals(paths[j], u, nodes)
                    out[j] = u * iA + iB
        return GR, GL

    # --- tabulation in log u ------------------------------------------------------------------
    def _table(self, k: int) -> _LogTable:
        """Log-panel k of the tables: (lo, coefficients, tail), cached.

        Rows of the coefficients (Chebyshev in log|u| over [lo, lo + _LOG_PANEL]) are
        |u|^(-1/2) times G_R(c_j), G_L(c_j) and M(c_j) = G_R - G_L for every critical point.
        """
        if k not in self._tables:
            lo = math.log(self.u_min) + k * _LOG_PANEL
            ell = lo + 0.5 * _LOG_PANEL * (first_kind_points(_LOG_DEGREE + 1) + 1.0)
            GR, GL = self._critical_values(self.nu * np.exp(ell))
            vals = np.concatenate([GR, GL, GR - GL]) * np.exp(-0.5 * ell)
            cf = first_kind_coefficients(vals)
            tail = float(np.max(np.abs(cf[:, -3:])) / max(np.max(np.abs(cf)), 1e-300))
            self._tables[k] = _LogTable(lo, cf, tail)
        return self._tables[k]

    def _tabulated(self, u: np.ndarray, rows: slice) -> np.ndarray:
        """Rows ``rows`` of the tables at the speeds u: shape (rows, len(u))."""
        ell = np.log(np.abs(u))
        k = np.maximum(np.floor((ell - math.log(self.u_min)) / _LOG_PANEL), 0).astype(np.int64)
        out = None
        panels = np.unique(k)
        for kp in panels:
            idx = slice(None) if panels.size == 1 else np.flatnonzero(k == kp)
            lo, cf, _ = self._table(int(kp))
            cf = cf[rows]
            x = 2.0 * (ell[idx] - lo) / _LOG_PANEL - 1.0
            V = vandermonde(x, cf.shape[1])
            vals = (cf.real @ V + 1j * (cf.imag @ V)) * np.exp(0.5 * ell[idx])
            if out is None:
                out = np.empty((vals.shape[0], u.size), complex)
            out[:, idx] = vals
        return out

    def table_tail(self) -> float:
        """Largest relative size of the last Chebyshev coefficients of the tables built so far."""
        return max((t.tail for t in self._tables.values()), default=0.0)

    # --- the integrals ------------------------------------------------------------------------
    def full(self, u, tabulated: bool = True) -> np.ndarray:
        """W(u) over the whole period (|u| >= u_min, sign nu)."""
        u = np.atleast_1d(np.asarray(u, dtype=float))
        nc = self.c.size
        if tabulated:
            M = self._tabulated(u, slice(2 * nc, 3 * nc))
        else:
            GR, GL = self._critical_values(u)
            M = GR - GL
        phase = np.exp(1j * u[None, :] * self.K1c[:, None])
        return np.sum(phase * M, axis=0)

    def partial(self, u, s, tabulated: bool = True) -> np.ndarray:
        """W(u; 0, s) for 0 <= s <= T (|u| >= u_min, sign nu); u and s of equal length."""
        u = np.atleast_1d(np.asarray(u, dtype=float))
        s = np.atleast_1d(np.asarray(s, dtype=float))
        pm = self.pm
        nc = self.c.size
        if tabulated:
            G = self._tabulated(u, slice(0, 2 * nc))
            GR, GL = G[:nc], G[nc:]
        else:
            GR, GL = self._critical_values(u)
        K1c = self.K1c
        phase = np.exp(1j * u[None, :] * K1c[:, None])
        gr, gl = phase * GR, phase * GL
        # piece j: c_j <= s < c_{j+1}
        j = np.clip(np.searchsorted(self.c, s, side="right") - 1, 0, self.c.size - 2)
        # sum_{i<=j} G_R(c_i) - sum_{0<i<=j} G_L(c_i), i.e. int_0^{c_j} plus the path at c_j
        cum_r = np.cumsum(gr, axis=0)
        cum_l = np.cumsum(gl, axis=0)
        cols = np.arange(u.size)
        head = cum_r[j, cols] - cum_l[j, cols]  # = int_0^{c_j} + Gamma_R(c_j)
        out = np.empty(u.size, complex)
        k1s = pm.K1(s)
        near_l = np.abs(u) * np.abs(k1s - K1c[j]) < P_NEAR
        near_r = np.abs(u) * np.abs(K1c[j + 1] - k1s) < P_NEAR
        # near the left end: int_0^{c_j} + GL on [c_j, s]
        a = near_l
        if a.any():
            out[a] = (head[a] - gr[j[a], cols[a]]) + self._near(u[a], j[a], s[a], True)
        b = near_r & ~near_l
        if b.any():
            # int_0^{c_{j+1}} - GL on [s, c_{j+1}]
            whole = head[b] - gl[j[b] + 1, cols[b]]
            out[b] = whole - self._near(u[b], j[b] + 1, s[b], False)
        m = ~(near_l | near_r)
        if m.any():
            out[m] = head[m] - self._sample_paths(u[m], s[m])
        return out

    def _near(self, u, j, s, forward: bool):
        """int from c_j to s (forward) or from s to c_j, s within a phase P_NEAR of c_j."""
        out = np.empty(u.size, complex)
        for jj in np.unique(j):
            idx = np.flatnonzero(j == jj)
            win, c = self.windows[jj], self.c[jj]
            inside = np.abs(s[idx] - c) <= 0.9 * win.half
            ends = (np.full(idx.size, c), s[idx]) if forward else (s[idx], np.full(idx.size, c))
            k = idx[inside]
            if k.size:
                out[k] = _gauss_near(win, u[k], ends[0][inside], ends[1][inside])
            k = idx[~inside]
            if k.size:
                out[k] = _gauss(self.pm, u[k], ends[0][~inside], ends[1][~inside])
        return out

    def _sample_paths(self, u, s):
        """int along the descent path leaving s (a regular point), for each (u, s).

        The path K1(h) = K1(s) + i nu tau, tau = p/|u| (Gauss-Laguerre in p, the weight
        e^{-p}), found by Newton's method from the series reversion. Where a path leaves its
        window (or Newton fails) the piece is done by composite Gauss-Legendre on the real axis
        instead; ``self.fallbacks`` counts those.
        """
        p, w = gauss_laguerre(_SAMPLE_NODES)
        out = np.empty(u.size, complex)
        which = np.rint(s / (self.pm.period / _SAMPLE_WINDOWS)).astype(np.int64)
        bad = np.zeros(u.size, bool)
        ks = np.unique(which)
        for k, win in zip(ks, self._sample_windows(ks), strict=True):
            idx = np.flatnonzero(which == k)
            sk, uk = s[idx], u[idx]
            tau = p[None, :] / np.abs(uk)[:, None]
            # a few values per sample: the four series in one stacked evaluation
            k1s, d1, d2, d3 = series_values(win.taylor, sk)[:, :, None]
            d2, d3 = d2 / 2.0, d3 / 6.0
            # z = y/d1 - d2 y^2/d1^3 + (2 d2^2 - d1 d3) y^3/d1^5 with y = i nu tau imaginary
            h = (sk[:, None] + d2 * tau**2 / d1**3) + 1j * self.nu * (
                tau / d1 - (2 * d2**2 - d1 * d3) * tau**3 / d1**5)
            target = k1s + 1j * self.nu * tau
            # a path that runs off (Newton diverging far outside the window) may overflow:
            # such samples are flagged below (far, not finite, large step) and redone
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                for _ in range(3):  # Newton; the last residual bounds the error of the update
                    r = win.K1(h) - target
                    d = win.K1prime(h)
                    h = h - r / d
                dh = 1j * self.nu / d  # K1' one step back: off by O(r^2), below round-off
                A, B = win.amplitudes(h)
                f = (uk[:, None] * A + B) * dh
                out[idx] = np.exp(1j * uk * k1s[:, 0]) * ((f @ w) / np.abs(uk))
                # the nodes that carry weight (e^{-p} > 1e-11) must stay inside the window
                far = np.max(np.abs(h[:, p < 25.0] - win.centre), axis=1) > win.half
                # Newton's last step small: the update left an error of its square (relative)
                step = np.max(np.abs(r / d), axis=1) / np.max(np.abs(h - sk[:, None]), axis=1)
            bad[idx] = far | ~np.isfinite(out[idx]) | ~(step <= 1e-7)
        if bad.any():
            out[bad] = self._sample_fallback(u[bad], s[bad])
        self.fallbacks += int(bad.sum())
        return out

    def _sample_fallback(self, u, s):
        """The path integral from s, by composite Gauss-Legendre toward the nearer end."""
        # Gamma_s = Gamma_R(c_j) - int_{c_j}^s: the caller subtracts Gamma_s from the head
        j = np.clip(np.searchsorted(self.c, s, side="right") - 1, 0, self.c.size - 2)
        GR = self._tabulated(u, slice(0, self.c.size))
        cols = np.arange(u.size)
        head = np.exp(1j * u * self.K1c[j]) * GR[j, cols]
        phase = np.abs(u) * np.abs(self.pm.K1(s) - self.K1c[j])
        out = np.empty(u.size, complex)
        for i in range(u.size):
            panels = int(phase[i] // 30.0) + 2
            out[i] = head[i] - _gauss(self.pm, u[i : i + 1], self.c[j[i] : j[i] + 1],
                                      s[i : i + 1], panels)[0]
        return out

    def _sample_window(self, k: int) -> _Window:
        """Window k of the output samples: centre k T/n, half-width T/n (n = _SAMPLE_WINDOWS),
        re-interpolated from the period map inside [0, T]; at the ends the critical windows."""
        return self._sample_windows([k])[0]

    def _sample_windows(self, ks) -> list[_Window]:
        """:meth:`_sample_window` of each k in ``ks``; the missing ones are built together."""
        ks = [int(k) for k in ks]
        missing = sorted({k for k in ks if 0 < k < _SAMPLE_WINDOWS}
                         - set(self._sample_window_cache))
        if missing:
            pm = self.pm
            step = pm.period / _SAMPLE_WINDOWS
            inner = np.array(missing, dtype=float)
            domains = np.stack([(inner - 1) * step, (inner + 1) * step], axis=1)
            funcs = (pm.K1, pm.K1.deriv(), pm.K2, pm.Ia, pm.Ib)
            # short windows: degree ~20; the trailing coefficients below 1e-15 of the largest
            # are the period map's round-off, re-interpolated
            rows = _interpolate_many(lambda t: np.stack([f(t) for f in funcs]), domains,
                                     trim=1e-15, degree=16)
            for k, row in zip(missing, rows, strict=True):
                self._sample_window_cache[k] = _Window(k * step, step, *row)
        return [self.windows[0] if k == 0 else self.windows[-1] if k == _SAMPLE_WINDOWS
                else self._sample_window_cache[k] for k in ks]


_GAUSS_NEAR = gauss_legendre(32)


def _gauss(pm, u, a, b, panels: int = 2) -> np.ndarray:
    """W(u; a, b) by ``panels`` 24-point Gauss-Legendre panels of the period map's series."""
    out = np.zeros(u.size, complex)
    for k in range(panels):
        lo = a + (b - a) * k / panels
        hi = a + (b - a) * (k + 1) / panels
        out += pm.segment_integrals(u, lo, hi)
    return out


def _gauss_near(win: _Window, u, a, b) -> np.ndarray:
    """W(u; a, b) by one 32-point Gauss-Legendre rule on the window's series.

    For a segment from a critical point to a sample within a phase P_NEAR (40 rad) of it:
    32 nodes integrate exp(i kappa x) on [-1, 1] to 1e-15 up to kappa ~ 25.
    """
    x, w = _GAUSS_NEAR
    half = 0.5 * (b - a)
    s = a[:, None] + half[:, None] * (x[None, :] + 1.0)
    A, B = win.amplitudes(s)
    f = np.exp(1j * u[:, None] * win.K1(s)) * (u[:, None] * A + B)
    return (f @ w) * half


def _half_widths(c: np.ndarray, stationary: np.ndarray, period: float) -> np.ndarray:
    """Window half-width at each critical point: T/4, or half the distance to the nearest
    other critical point (stationary points counted with their images one period away)."""
    st = c[stationary]
    others = np.concatenate([c, st - period, st + period])
    half = np.empty(c.size)
    for j, cj in enumerate(c):
        d = np.abs(others - cj)
        d = d[d > 1e-12 * period]
        half[j] = min(period / 4.0, 0.5 * float(d.min()))
    return half


def _decay_speed(t_max: float) -> float:
    """P_DECAY / t_max^2, the speed from which a path reaching t_max suffices (inf for a path
    of no length: (1e-300)^2 underflowed to 0 and the division raised ZeroDivisionError)."""
    return P_DECAY / t_max**2 if t_max > 1e-150 else math.inf


def u_min_bound(pm) -> float:
    """A lower bound of the u_min of :func:`oscillatory_rule`, from Taylor data alone.

    A path reaches at most |h - c| = _REACH w, so t_max <= _REACH w sqrt(|K1''|/2) at a
    stationary point and sqrt(_REACH w |K1'|) at a regular end; u_min = P_DECAY / t_max^2.
    Cheap (no windows, no paths): the engine skips building a rule that could not be used.
    """
    c, stationary = critical_points(pm)
    reach = _REACH * _half_widths(c, stationary, pm.period)
    d1, d2 = pm.K1.deriv(), pm.K1.deriv(2)
    bound = 0.0
    for cj, st, r in zip(c, stationary, reach, strict=True):
        if st:
            t_max = r * math.sqrt(abs(float(d2(cj))) / 2.0)
        else:
            t_max = math.sqrt(r * abs(float(d1(cj))))
        bound = max(bound, _decay_speed(t_max))
    return bound


def u_min_floor(pm) -> float:
    """A lower bound of :func:`u_min_bound` from the Taylor data at s = 0 alone (cheaper).

    s = 0 is always a critical point and its window half-width is at most T/4, so its path
    reaches t_max <= max(r sqrt(|K1''(0)|/2), sqrt(r |K1'(0)|)) with r = _REACH T/4, whether
    it is stationary or not; u_min_bound is at least P_DECAY / t_max^2 of that point.
    """
    r = _REACH * pm.period / 4.0
    d1, d2 = (abs(float(f(0.0))) for f in (pm.K1.deriv(), pm.K1.deriv(2)))
    t_max = max(r * math.sqrt(d2 / 2.0), math.sqrt(r * d1))
    return _decay_speed(t_max)


def oscillatory_rule(pm, nu: int = 1) -> OscillatoryRule | None:
    """The rule for speeds of sign ``nu``, or None where it does not apply.

    It does not apply at a degenerate stationary point (K1' = K1'' = 0, e.g. a control whose
    angle touches 0 without crossing) or where a path cannot be traced and interpolated to the
    tolerance (the composite rule is then used at every speed).
    """
    T = pm.period
    c, stationary = critical_points(pm)
    d2 = pm.K1.deriv(2)
    scale = float(np.max(np.abs(d2(np.linspace(0.0, T, 257)))))
    if np.any(np.abs(d2(c[stationary])) < 1e-6 * scale):
        return None  # degenerate stationary point (K1' = K1'' = 0)
    half = _half_widths(c, stationary, T)
    try:
        windows = _windows(pm, c, half)
    except RollerRacerError:
        return None  # a window not resolved within _WINDOW_DEGREE: the composite rule it is
    right, left = [], []
    t_min = math.inf
    for j, cj in enumerate(c):
        win = windows[j]
        try:
            r = _trace(win, float(cj), bool(stationary[j]), +1, nu) if j < c.size - 1 else None
            lft = _trace(win, float(cj), bool(stationary[j]), -1, nu) if j > 0 else None
        except ValueError:
            return None
        for path in (r, lft):
            if path is not None:
                t_min = min(t_min, path.t_max)
        right.append(r)
        left.append(lft)
    u_min = P_DECAY / t_min**2
    return OscillatoryRule(pm, nu, c, stationary, windows, right, left, u_min)


def _modulus_scale(pm, u) -> np.ndarray:
    """int_0^T |E (u + Ib)| ds, the scale of the composite rule's tolerance, for each u."""
    s, w = gauss_legendre_on(64, 0.0, pm.period)
    E, Ib = np.exp(pm.Ia(s)), pm.Ib(s)
    return np.abs(np.asarray(u, dtype=float)[:, None] + Ib[None, :]) @ (E * w)


def checked_rule(pm, nu: int, tol: float, u_top: float) -> OscillatoryRule | None:
    """The rule for speeds of sign ``nu`` up to |u| = ``u_top``, if it passes its checks.

    Checks: the interpolation tails of the paths and of the log-u tables are below ``tol`` (or
    the round-off floor 1e-13 of the path interpolants, whichever is larger), and W(u) at
    |u| = u_min, sqrt(u_min u_top) and u_top agrees with the composite rule within ``tol``
    times int |E (u + Ib)| (the composite rule's own accuracy). None when a check fails, the
    rule does not apply, or u_top < u_min (nothing to gain).
    """
    rule = oscillatory_rule(pm, nu)
    if rule is None or rule.u_min >= u_top:
        return None
    speeds = nu * np.array([rule.u_min, math.sqrt(rule.u_min * u_top), u_top])
    W = rule.full(speeds)
    for k in range(int((math.log(u_top) - math.log(rule.u_min)) // _LOG_PANEL) + 1):
        rule._table(k)
    tails = [p.tail for p in rule.right + rule.left if p is not None] + [rule.table_tail()]
    if max(tails) > max(tol, _PATH_TAIL):
        return None
    error = np.abs(W - pm.c1_displacement(speeds, tol=tol)) / _modulus_scale(pm, speeds)
    if not np.all(error <= tol):
        return None
    return rule


class SpeedSplit:
    """Which rule integrates a period started with v1 = u, and both rules behind one call.

    Steepest descent where a checked rule of the sign of u exists and |u| >= its u_min (and
    the composite rule would need more than ``min_panels`` panels there); the composite
    Gauss-Legendre rule of the period map elsewhere.
    """

    #: composite panels below which the composite rule is kept (it is then as cheap)
    min_panels = 4

    def __init__(self, pm, tol: float, u_values: np.ndarray):
        self.pm, self.tol = pm, tol
        self.rules: dict[int, OscillatoryRule | None] = {}
        self.u_switch = {+1: math.inf, -1: math.inf}
        self.sample_evaluations = _SAMPLE_NODES
        self.period_evaluations = 0
        u_values = np.asarray(u_values, dtype=float)
        bound = None
        for nu in (+1, -1):
            same = u_values[np.sign(u_values) == nu]
            top = float(np.max(np.abs(same))) if same.size else 0.0
            if top <= 0.0 or pm.panel_count(top, tol) <= self.min_panels:
                continue
            if top < u_min_floor(pm):
                continue  # below every u_min_bound: no need to find the critical points
            if bound is None:
                bound = u_min_bound(pm)
            if top < bound:
                continue
            rule = checked_rule(pm, nu, tol, top)
            self.rules[nu] = rule
            if rule is not None:
                self.u_switch[nu] = rule.u_min
                self.period_evaluations = max(self.period_evaluations, rule.c.size)

    def uses_rule(self, u: np.ndarray) -> np.ndarray:
        """True where the period started with v1 = u is done by steepest descent."""
        u = np.asarray(u, dtype=float)
        plus, minus = self.u_switch[+1], self.u_switch[-1]
        return np.where(u > 0, u >= plus, -u >= minus) & (
            self.pm.panel_count(u, self.tol) > self.min_panels)

    def _by_sign(self, u, method, *args):
        out = np.empty(u.size, complex)
        for nu in (+1, -1):
            idx = np.flatnonzero(np.sign(u) == nu)
            if idx.size:
                out[idx] = getattr(self.rules[nu], method)(u[idx], *(a[idx] for a in args))
        return out

    def displacement(self, u: np.ndarray) -> np.ndarray:
        """W(u) by the rule that the engine chooses for each u."""
        u = np.asarray(u, dtype=float)
        rule = self.uses_rule(u)
        out = np.empty(u.size, complex)
        out[rule] = self.full(u[rule])
        out[~rule] = self.pm.c1_displacement(u[~rule], tol=self.tol)
        return out

    def full(self, u: np.ndarray) -> np.ndarray:
        """W(u) by steepest descent (every u with uses_rule)."""
        return self._by_sign(np.asarray(u, dtype=float), "full")

    def partial(self, u: np.ndarray, s: np.ndarray) -> np.ndarray:
        """W(u; 0, s) by steepest descent (every u with uses_rule)."""
        return self._by_sign(np.asarray(u, dtype=float), "partial", np.asarray(s, float))

    def setup_evaluations(self) -> int:
        """Integrand values spent on the paths and tables (counted once per run)."""
        total = 0
        for rule in self.rules.values():
            if rule is not None:
                paths = sum(p is not None for p in rule.right + rule.left)
                tables = len(rule._tables)
                total += paths * (_PATH_NODES + tables * (_LOG_DEGREE + 1) * _Q_NODES)
        return total
