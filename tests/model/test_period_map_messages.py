"""The period map's own messages around the shared Chebyshev rule (numerics.interpolants)."""

from __future__ import annotations

import numpy as np
import pytest

from rollerracer.errors import InvalidParameterError, RollerRacerError
from rollerracer.model.period_map import MAX_DEGREE, chebyshev_on_period
from rollerracer.numerics import interpolant


def test_on_period_is_the_interval_from_zero():
    a = chebyshev_on_period(np.cos, 2.0)
    b = interpolant(np.cos, 0.0, 2.0, max_degree=MAX_DEGREE)
    assert tuple(a.domain) == (0.0, 2.0) and np.array_equal(a.coef, b.coef)


def test_an_unresolved_period_names_the_budget_and_the_likely_cause():
    with pytest.raises(RollerRacerError, match="degree budget 64.*S1 comes too close"):
        chebyshev_on_period(lambda t: np.abs(t - 1.0), 2.0, max_degree=64)


def test_an_overflow_over_the_period_is_an_invalid_parameter():
    with pytest.raises(InvalidParameterError, match="overflow over one period"):
        chebyshev_on_period(lambda t: np.exp(1e3 * t), 1.0)
