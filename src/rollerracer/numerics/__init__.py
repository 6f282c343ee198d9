"""Numerical building blocks shared by the model and the engines, written once.

* :mod:`.chebyshev` -- Chebyshev points of the first kind, coefficients from values there,
  Clenshaw evaluation of several series at once, the Vandermonde rows, and the adaptive
  interpolation rule (degree doubled until the tail of the coefficients is below a tolerance);
* :mod:`.quadrature` -- cached Gauss-Legendre and Gauss-Laguerre rules, and Gauss-Legendre
  mapped to an interval;
* :mod:`.cache` -- :class:`BoundedCache`, the bounded memo table of computed node tables.

This layer knows nothing of the Roller Racer: it imports only numpy and
:mod:`rollerracer.errors`.
"""

from __future__ import annotations

from .cache import BoundedCache
from .chebyshev import (
    clenshaw,
    first_kind_coefficients,
    first_kind_points,
    interpolant,
    interpolants,
    series_values,
    vandermonde,
)
from .quadrature import gauss_laguerre, gauss_legendre, gauss_legendre_on

__all__ = [
    "BoundedCache",
    "clenshaw",
    "first_kind_coefficients",
    "first_kind_points",
    "interpolant",
    "interpolants",
    "series_values",
    "vandermonde",
    "gauss_laguerre",
    "gauss_legendre",
    "gauss_legendre_on",
]
