"""Gauss rules: Gauss-Legendre on [-1, 1] or an interval, Gauss-Laguerre on [0, inf).

numpy computes the nodes by an eigenvalue problem; the rules here are cached and returned as
read-only arrays, so that every caller shares one copy and none can change it for the others.
An n-point rule integrates polynomials of degree 2n - 1 exactly (against its weight).
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.polynomial.laguerre import laggauss
from numpy.polynomial.legendre import leggauss

__all__ = ["gauss_legendre", "gauss_laguerre", "gauss_legendre_on"]


def _frozen(x: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    x.flags.writeable = False
    w.flags.writeable = False
    return x, w


@functools.lru_cache(maxsize=64)
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes (ascending) and weights of the n-point Gauss-Legendre rule on [-1, 1] (cached)."""
    return _frozen(*leggauss(int(n)))


@functools.lru_cache(maxsize=16)
def gauss_laguerre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of the n-point Gauss-Laguerre rule: int_0^inf e^{-p} f(p) dp (cached)."""
    return _frozen(*laggauss(int(n)))


def gauss_legendre_on(n: int, a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """The n-point Gauss-Legendre rule mapped to [a, b]: nodes a + (b - a)(x + 1)/2 and weights
    (b - a) w / 2 (new arrays: the caller may scale them)."""
    x, w = gauss_legendre(n)
    half = 0.5 * (b - a)
    return a + half * (x + 1.0), half * w
