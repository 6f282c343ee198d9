"""The Chebyshev routines against exact results and numpy's own routes.

References: numpy.polynomial.chebyshev (chebval, chebvander, chebpts1) as the independent
route for evaluation; the Chebyshev expansion of exp, e^x = I_0(1) + 2 sum_k I_k(1) T_k(x)
(modified Bessel functions, scipy.special.iv), for the coefficients; the Bernstein-ellipse
rate rho = a + sqrt(a^2 + 1) of a pole at +-i a for the spectral accuracy of the Runge
function 1/(1 + x^2/a^2).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from numpy.polynomial import Chebyshev
from numpy.polynomial.chebyshev import chebval, chebvander
from scipy.special import iv

from rollerracer.errors import InvalidParameterError, RollerRacerError
from rollerracer.numerics import (
    clenshaw,
    first_kind_coefficients,
    first_kind_points,
    interpolant,
    interpolants,
    series_values,
    vandermonde,
)

RNG = np.random.default_rng(18)


@pytest.mark.parametrize("n", [1, 2, 5, 16, 49])
def test_first_kind_points_are_the_roots_of_T_n_ascending(n):
    x = first_kind_points(n)
    assert np.all(np.diff(x) > 0)
    np.testing.assert_allclose(np.sort(np.cos(np.pi * (np.arange(n) + 0.5) / n)), x,
                               atol=1e-15)
    np.testing.assert_allclose(chebval(x, [0] * n + [1]), 0.0, atol=1e-13)  # T_n(x) = 0


@pytest.mark.parametrize("n", [1, 3, 8, 25, 64])
def test_coefficients_of_a_polynomial_are_recovered(n):
    """Values of a degree n-1 Chebyshev series at the n points give back its coefficients."""
    c = RNG.normal(size=(2, 3, n)) + 1j * RNG.normal(size=(2, 3, n))
    values = np.stack([[chebval(first_kind_points(n), row.real)
                        + 1j * chebval(first_kind_points(n), row.imag) for row in block]
                       for block in c])
    np.testing.assert_allclose(first_kind_coefficients(values), c, atol=1e-13)


def test_the_coefficients_of_exp_are_the_bessel_values():
    n = 24
    coef = first_kind_coefficients(np.exp(first_kind_points(n)))
    exact = 2.0 * iv(np.arange(n), 1.0)
    exact[0] /= 2.0
    np.testing.assert_allclose(coef, exact, rtol=0, atol=2e-16 * n)


@pytest.mark.parametrize("terms", [1, 2, 3, 7, 40])
def test_clenshaw_is_chebval_bitwise(terms):
    coef = RNG.normal(size=(5, terms))
    for x in (RNG.uniform(-1, 1, 33), RNG.uniform(-1, 1, (4, 6)),
              RNG.uniform(-1, 1, 9) + 1j * RNG.uniform(-0.5, 0.5, 9), np.float64(0.3)):
        values = clenshaw(coef, x)
        assert values.shape == (5, *np.shape(x))
        for row, v in zip(coef, values, strict=True):
            assert np.array_equal(v, chebval(x, row))


def test_vandermonde_rows_are_numpys_columns():
    x = RNG.uniform(-1, 1, 50)
    np.testing.assert_allclose(vandermonde(x, 12), chebvander(x, 11).T, rtol=0, atol=1e-14)
    assert vandermonde(x, 1).shape == (1, 50)


def test_series_values_of_one_domain_are_each_series_bitwise():
    domain = [0.5, 3.0]
    series = [Chebyshev(RNG.normal(size=m), domain=domain) for m in (1, 4, 17)]
    x = RNG.uniform(0.5, 3.0, (3, 7))
    values = series_values(series, x)
    for f, v in zip(series, values, strict=True):
        assert np.array_equal(v, f(x))


def test_an_entire_function_on_any_interval_to_round_off():
    series = interpolant(np.exp, 1.0, 3.0)
    x = np.linspace(1.0, 3.0, 1001)
    assert np.max(np.abs(series(x) / np.exp(x) - 1.0)) < 1e-14
    assert tuple(series.domain) == (1.0, 3.0)


def test_a_polynomial_is_interpolated_exactly_and_trimmed_to_its_degree():
    p = Chebyshev([0.5, -1.0, 0.25, 2.0], domain=[-2.0, 5.0])
    series = interpolant(p, -2.0, 5.0, trim=1e-14)  # the rest is round-off, ~1e-16
    assert series.degree() == 3
    np.testing.assert_allclose(series.coef, p.coef, atol=1e-14)


@pytest.mark.parametrize(("a", "n1", "n2"), [(0.2, 40, 80), (0.5, 16, 32)])
def test_runge_function_converges_at_the_bernstein_ellipse_rate(a, n1, n2):
    """The degree-n interpolant of 1/(1 + x^2/a^2) has max error ~ C rho^-n on [-1, 1]."""
    def f(x):
        return 1.0 / (1.0 + (x / a) ** 2)

    rho = a + np.sqrt(a * a + 1.0)
    x = np.linspace(-1.0, 1.0, 4001)
    errors = {}
    for n in (n1, n2):  # even degrees (f is even), errors well above round-off
        c = first_kind_coefficients(f(first_kind_points(n + 1)))
        errors[n] = np.max(np.abs(chebval(x, c) - f(x)))
    assert errors[n2] > 1e-12
    rate = (np.log(errors[n1]) - np.log(errors[n2])) / (n2 - n1)
    assert rate == pytest.approx(np.log(rho), rel=0.05)


def test_a_shorter_tail_never_needs_a_higher_degree():
    """The tail of the last six coefficients is at most that of the last eight."""
    def f(x):
        return 1.0 / (1.0 + 25.0 * x**2)  # Runge: geometric decay, slow

    six = interpolant(f, -1.0, 1.0, tail_terms=6)
    eight = interpolant(f, -1.0, 1.0, tail_terms=8)
    assert six.degree() <= eight.degree()
    x = np.linspace(-1.0, 1.0, 2001)
    assert np.max(np.abs(six(x) - f(x))) < 1e-12


def test_shared_interpolation_gives_each_function_its_own_series():
    domains = [(0.0, 1.0), (-2.0, 3.0)]

    def funcs(t):
        return np.stack([np.sin(3 * t), np.exp(np.cos(t)), 1.0 / (1.3 + np.cos(t))])

    together = interpolants(funcs, domains)
    for w, (lo, hi) in enumerate(domains):
        for k in range(3):
            alone = interpolant(lambda t, k=k: funcs(t)[k], lo, hi)
            assert np.array_equal(together[w][k].coef, alone.coef)


def test_an_unresolved_function_exceeds_the_degree_budget():
    with pytest.raises(RollerRacerError, match="degree budget 64"):
        interpolant(np.abs, -1.0, 1.0, max_degree=64)  # a kink: coefficients ~ 1/n^2


def test_non_finite_values_are_refused_at_once_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InvalidParameterError, match="not finite"):
            interpolant(lambda x: np.exp(1e3 * x), 0.0, 1.0)
