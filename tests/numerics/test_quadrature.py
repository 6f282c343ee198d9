"""Gauss rules against exact integrals of monomials: an n-point rule is exact to degree 2n - 1
and no further (the moments are the closed forms 2/(k+1), k!, (b^(k+1) - a^(k+1))/(k+1))."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollerracer.numerics import gauss_laguerre, gauss_legendre, gauss_legendre_on


@pytest.mark.parametrize("n", [1, 2, 3, 5, 8, 12, 17, 24, 32])
def test_gauss_legendre_is_exact_to_degree_2n_minus_1(n):
    x, w = gauss_legendre(n)
    for k in range(2 * n):
        exact = 2.0 / (k + 1) if k % 2 == 0 else 0.0
        assert abs(np.dot(w, x**k) - exact) <= 1e-14 * max(1.0, n / 4)
    # degree 2n is not integrated exactly: the rule's error there is 2^(2n+1) (n!)^4 /
    # ((2n+1) ((2n)!)^3) times (2n)! (the error formula with f^(2n) = (2n)!), far from round-off
    error = abs(np.dot(w, x ** (2 * n)) - 2.0 / (2 * n + 1))
    expected = 2.0 ** (2 * n + 1) * math.factorial(n) ** 4 / (
        (2 * n + 1) * math.factorial(2 * n) ** 2)
    assert error == pytest.approx(expected, rel=1e-6) or expected < 1e-12


@pytest.mark.parametrize("n", [1, 2, 4, 8, 12, 16])
def test_gauss_laguerre_is_exact_to_degree_2n_minus_1(n):
    p, w = gauss_laguerre(n)
    for k in range(2 * n):
        exact = math.factorial(k)  # int_0^inf p^k e^{-p} dp
        assert abs(np.dot(w, p**k) - exact) <= 1e-12 * exact
    assert np.all(p > 0) and np.all(np.diff(p) > 0) and np.all(w > 0)


def test_mapped_rule_integrates_monomials_on_an_interval():
    a, b, n = -0.7, 2.3, 9
    s, w = gauss_legendre_on(n, a, b)
    assert np.all((s > a) & (s < b))
    for k in range(2 * n):
        exact = (b ** (k + 1) - a ** (k + 1)) / (k + 1)
        assert abs(np.dot(w, s**k) - exact) <= 1e-13 * max(1.0, abs(exact))


def test_the_cached_rules_are_shared_and_read_only():
    x, w = gauss_legendre(7)
    assert gauss_legendre(7)[0] is x
    with pytest.raises(ValueError):
        x[0] = 0.0
    p, _ = gauss_laguerre(5)
    with pytest.raises(ValueError):
        p[0] = 0.0
    # the mapped rule is a new array: a caller may scale it without touching the cache
    s, v = gauss_legendre_on(7, 0.0, 1.0)
    v *= 2.0
    assert np.array_equal(gauss_legendre(7)[1], w)
