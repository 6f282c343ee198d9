"""The derived reduced equation against (2.6) as printed, term by term.

Exact check: the difference is reduced with the Weierstrass substitution u = tan(phi/2),
which turns every trigonometric expression into a rational function of u, so ``cancel``
decides identity.  The numeric check compares the generated code with the printed formulas.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from rollerracer.model import Model
from rollerracer.params import ReducedParams
from rollerracer.symbolic import paper
from rollerracer.symbolic.symbols import REDUCED, ddphi, dphi, k1, k2, phi, v1

u = sp.Symbol("u", real=True)


def _rational(expr: sp.Expr) -> sp.Expr:
    return expr.subs({sp.sin(phi): 2 * u / (1 + u**2), sp.cos(phi): (1 - u**2) / (1 + u**2)})


@pytest.fixture(scope="module")
def derived_dv1() -> sp.Expr:
    from rollerracer.symbolic.quasi_velocity import derive
    from rollerracer.symbolic.reduction import to_reduced

    return to_reduced(derive().dv1)


@pytest.mark.parametrize(
    ("name", "select"),
    [
        ("A", lambda e: sp.diff(e, v1).subs({k1: 0, k2: 0})),
        ("C", lambda e: -sp.diff(e, v1).subs(dphi, 0)),
        ("B", lambda e: -e.subs(v1, 0).subs({k1: 0, k2: 0})),
        ("D", lambda e: e.subs(v1, 0) - e.subs(v1, 0).subs({k1: 0, k2: 0})),
    ],
)
def test_each_printed_coefficient_of_2_6_is_derived(derived_dv1, name, select):
    difference = _rational(select(derived_dv1) - getattr(paper, name))
    assert sp.cancel(sp.together(difference)) == 0


def test_derived_equation_is_linear_in_v1(derived_dv1):
    assert sp.diff(derived_dv1, v1, 2) == 0


def test_generated_code_matches_printed_formulas_numerically():
    rng = np.random.default_rng(7)
    printed = sp.lambdify((phi, dphi, ddphi, v1, *REDUCED), paper.DV1, "numpy")
    for _ in range(20):
        params = ReducedParams(
            J1=rng.uniform(1, 40), J2=rng.uniform(-5, 5), M=rng.uniform(0.5, 5),
            c1=rng.uniform(0.5, 3), c2=rng.uniform(0.5, 3), delta=rng.uniform(-5, 5),
            eps=rng.uniform(-3, 3), k1=rng.uniform(0, 1), k2=rng.uniform(0, 1),
            b1=rng.uniform(0, 2), b2=rng.uniform(0, 2),
        )  # fmt: skip
        if params.c1 >= params.c2:  # keep S1 = c1 cos(phi) + c2 away from zero
            params = params.replace(c2=params.c1 + 0.5)
        state = rng.uniform(-3, 3, size=(4, 50))
        model = Model(params)
        args = [getattr(params, s.name) for s in REDUCED]
        np.testing.assert_allclose(
            model.dv1(*state), printed(*state, *args), rtol=1e-11, atol=1e-11
        )
