"""Chebyshev series: points, coefficients from values, evaluation, adaptive interpolation.

Conventions: the points of the first kind are x_j = cos(pi (j + 1/2) / n) in ascending order
(numpy's ``chebpts1``); coefficient arrays carry the terms T_0, T_1, ... along their last axis
(:func:`first_kind_coefficients`, :func:`clenshaw`); series are numpy ``Chebyshev`` objects
with a domain and the window [-1, 1].
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.polynomial import Chebyshev
from numpy.polynomial.chebyshev import chebpts1, chebvander
from numpy.polynomial.polyutils import mapdomain, mapparms

from ..errors import InvalidParameterError, RollerRacerError

__all__ = ["first_kind_points", "first_kind_coefficients", "vandermonde", "clenshaw",
           "series_values", "interpolant", "interpolants"]

#: the window of numpy's Chebyshev series
WINDOW = (-1.0, 1.0)


def first_kind_points(n: int) -> np.ndarray:
    """The n Chebyshev points of the first kind on [-1, 1], ascending (the roots of T_n)."""
    return chebpts1(int(n))


def first_kind_coefficients(values: np.ndarray) -> np.ndarray:
    """Coefficients of the degree n - 1 interpolant through values at the n first-kind points.

    ``values`` holds the values at :func:`first_kind_points` (n) along its last axis (any
    leading axes, real or complex); the result has the same shape, the coefficient of T_k at
    index k. The discrete orthogonality of T_k on these points gives c_k = (2/n) sum_j f_j
    T_k(x_j), halved for k = 0.
    """
    values = np.asarray(values)
    n = values.shape[-1]
    coef = values @ (chebvander(first_kind_points(n), n - 1) * (2.0 / n))
    coef[..., 0] *= 0.5
    return coef


def vandermonde(x: np.ndarray, terms: int) -> np.ndarray:
    """T_0(x), ..., T_{terms-1}(x) as rows: shape (terms, x.size), by the three-term recurrence."""
    x = np.asarray(x, dtype=float).ravel()
    out = np.empty((terms, x.size))
    out[0] = 1.0
    if terms > 1:
        out[1] = x
    x2 = 2.0 * x
    for j in range(2, terms):
        np.multiply(x2, out[j - 1], out=out[j])
        out[j] -= out[j - 2]
    return out


def clenshaw(coef: np.ndarray, x) -> np.ndarray:
    """sum_k coef[i, k] T_k(x) for every row i of ``coef`` at the points x: ``(rows, *x.shape)``.

    numpy's recurrence (that of ``chebval``) run once on all rows: each row's values are
    bitwise those of ``chebval(x, coef[i])``; x may be complex.
    """
    x = np.asarray(x)
    c = np.asarray(coef).T  # (terms, rows)
    c = c.reshape(c.shape + (1,) * x.ndim)
    size = c.shape[0]
    if size == 1:
        return c[0] + 0.0 * x
    if size == 2:
        return c[0] + c[1] * x
    x2 = 2.0 * x
    c0, c1 = c[-2], c[-1]
    for i in range(3, size + 1):
        c0, c1 = c[-i] - c1, c0 + c1 * x2
    return c0 + c1 * x


def series_values(series: Sequence[Chebyshev], x) -> np.ndarray:
    """The values of several Chebyshev series of one domain at the points x:
    ``(len(series), *x.shape)``.

    :func:`clenshaw` on the stacked coefficients (the shorter series padded with zeros, which
    leave the recurrence exact): bitwise the values of each ``series[k](x)``, for one call.
    """
    off, scl = mapparms(series[0].domain, series[0].window)
    x = off + scl * np.asarray(x)
    size = max(f.coef.size for f in series)
    c = np.zeros((len(series), size))
    for k, f in enumerate(series):
        c[k, : f.coef.size] = f.coef
    return clenshaw(c, x)


def interpolant(func: Callable[[np.ndarray], np.ndarray], lo: float, hi: float,
                tol: float = 2e-14, *, degree: int = 32, trim: float = 1e-17,
                max_degree: int = 4096, tail_terms: int = 8) -> Chebyshev:
    """Chebyshev interpolant of ``func`` on [lo, hi], degree doubled from ``degree`` until
    converged, without its trailing coefficients below ``trim`` of the largest.

    Converged means the last ``tail_terms`` coefficients are below ``tol`` relative to the
    largest, or have reached the round-off plateau: below 1e-11 and no longer falling when
    the degree is doubled (a function with a relative round-off well above 1e-16 would
    otherwise double its degree to the budget for nothing). Above the budget ``max_degree``
    a tail still above 1e-10 is a RollerRacerError; non-finite values are refused at once
    (InvalidParameterError).
    """
    return interpolants(lambda t: np.asarray(func(t[0]))[None, None], [(lo, hi)], tol,
                        degree=degree, trim=trim, max_degree=max_degree,
                        tail_terms=tail_terms)[0][0]


def interpolants(func: Callable[[np.ndarray], Sequence[np.ndarray] | np.ndarray],
                 domains: Sequence[Sequence[float]] | np.ndarray, tol: float = 2e-14, *,
                 degree: int = 32, trim: float = 1e-17, max_degree: int = 4096,
                 tail_terms: int = 8) -> list[list[Chebyshev]]:
    """:func:`interpolant` of F functions on W intervals at once: ``[w][f]``.

    ``func(t)`` takes points of shape (W, n), row w in interval ``domains[w]``, and returns
    the values (F, W, n) (or anything that broadcasts to it): functions that share their work.
    Each function on each interval gets the series that :func:`interpolant` would give it
    alone (the same degrees tried, the same products: bitwise the same series); only the
    evaluations of a degree are shared.
    """
    domains = [tuple(float(v) for v in d) for d in domains]
    done: dict[tuple[int, int], Chebyshev] = {}
    previous: dict[tuple[int, int], tuple[Chebyshev, float]] = {}
    while True:
        x = first_kind_points(degree + 1)
        vander = chebvander(x, degree).T
        points = np.stack([mapdomain(x, WINDOW, d) for d in domains])
        with np.errstate(all="ignore"):  # an overflow is refused below, with a message
            values = func(points)
        count = len(values)
        for w, domain in enumerate(domains):
            for k in range(count):
                if (w, k) in done:
                    continue
                with np.errstate(all="ignore"):
                    c = np.dot(vander, np.broadcast_to(values[k], points.shape)[w])
                c[0] /= degree + 1
                c[1:] /= 0.5 * (degree + 1)
                series = Chebyshev(c, domain=list(domain))
                coef = np.abs(series.coef)
                if not np.all(np.isfinite(coef)):
                    raise InvalidParameterError(
                        f"function {k} has values that are not finite on [{domain[0]:.6g}, "
                        f"{domain[1]:.6g}] (an overflow)")
                scale = max(coef.max(), 1e-300)
                tail = coef[-tail_terms:].max() / scale
                last = previous.get((w, k))
                if tail <= tol:
                    done[(w, k)] = series.trim(trim * scale)
                elif last is not None and tail <= 1e-11 and tail > 0.25 * last[1]:
                    done[(w, k)] = last[0].trim(trim * scale)  # round-off plateau
                elif 2 * degree > max_degree:
                    if tail > 1e-10:
                        raise RollerRacerError(
                            f"function {k} is not resolved by {degree} Chebyshev terms (the "
                            f"degree budget {max_degree}; relative tail {tail:.1e})")
                    done[(w, k)] = series.trim(trim * scale)
                else:
                    previous[(w, k)] = (series, tail)
        if len(done) == len(domains) * count:
            return [[done[(w, k)] for k in range(count)] for w in range(len(domains))]
        degree *= 2
