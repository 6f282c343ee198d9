"""The two independent derivations agree, depend on reduced parameters only, and have form (2.5).

Route 1 (:mod:`rollerracer.symbolic.quasi_velocity`) applies the paper's quasi-velocity
equations (2.3) with multipliers; Route 2 (:mod:`rollerracer.symbolic.mechanics_route`) uses
Kane's method of ``sympy.physics.mechanics`` with explicit point forces and auxiliary speeds.

How identities are decided (exactly, not by sampling): replace ``cos(phi)``, ``sin(phi)`` by
polynomial variables C, S.  Two rational functions ``Na/Da`` and ``Nb/Db`` agree for every
``phi`` iff ``P = Na Db - Nb Da`` vanishes on the circle ``C^2 + S^2 = 1``.  Dividing by
``S^2 + C^2 - 1`` (monic in S) leaves ``r = r0 + r1 S`` with ``r0, r1`` free of S, equal to P on
the circle.  If r vanishes on the circle then at ``(C, +S)`` and ``(C, -S)`` we get
``r0 = r1 S = 0`` for every ``C`` in (-1, 1), so ``r0`` and ``r1`` are the zero polynomial.
Hence "remainder == 0" is a proof of the identity for all phi and all parameter values.  The
arithmetic is done in SymPy's sparse fraction field, which is fast enough for every test here.
"""

from __future__ import annotations

import random

import pytest
import sympy as sp
from sympy import QQ, lex
from sympy.polys.fields import field

from rollerracer.symbolic.mechanics_route import derive_with_mechanics
from rollerracer.symbolic.symbols import (
    I1,
    I2,
    J1,
    J2,
    PHYSICAL,
    REDUCED_OF_PHYSICAL,
    M,
    a1,
    a2,
    b1,
    b2,
    c1,
    c2,
    ddphi,
    delta,
    dphi,
    eps,
    k1,
    k2,
    m1,
    m2,
    phi,
    v1,
)

NAMES = ("dv1", "lambda1", "lambda2")
C, S = sp.symbols("C S", real=True)


def same_on_circle(a: sp.Expr, b: sp.Expr) -> bool:
    """Decide ``a == b`` for all phi and parameters (see the module docstring)."""
    a, b = (sp.sympify(e).xreplace({sp.cos(phi): C, sp.sin(phi): S}) for e in (a, b))
    assert not a.has(phi) and not b.has(phi), "phi must enter only through cos and sin"
    others = sorted((a.free_symbols | b.free_symbols) - {C, S}, key=str)
    K = field([S, C, *others], QQ, lex)[0]
    s, c = K.ring.gens[:2]
    fa, fb = K.from_expr(a), K.from_expr(b)
    return (fa.numer * fb.denom - fb.numer * fa.denom).rem(s**2 + c**2 - 1) == 0


@pytest.fixture(scope="module")
def route2():
    # no wall-clock assertion here: the derivation's time is a benchmark, and a loaded
    # machine made this fixture fail (102 s) where nothing was wrong
    return derive_with_mechanics()


@pytest.fixture(scope="module")
def route1():
    from rollerracer.symbolic.quasi_velocity import derive

    return derive()


@pytest.mark.parametrize("name", NAMES)
def test_routes_give_identical_expressions(route1, route2, name):
    """Same v1', same lambda1, same lambda2: an exact identity, for all phi and parameters."""
    assert same_on_circle(getattr(route1, name), getattr(route2, name))


def test_same_on_circle_is_not_vacuous(route2):
    """The identity test does see a wrong sign, a wrong factor and a wrong parameter."""
    lam = route2.lambda1
    assert not same_on_circle(lam, -lam)
    assert not same_on_circle(route2.dv1, route2.dv1 * (1 + sp.Rational(1, 10**6)))
    assert not same_on_circle(lam, lam.xreplace({a1: a2}))
    assert same_on_circle(sp.sin(phi) ** 2 * lam, lam - sp.cos(phi) ** 2 * lam)


# --- dependence on the reduced parameters only --------------------------------------------

mu = sp.Symbol("mu")  # the one free physical parameter left when the reduced ones are fixed


def physical_family(reduced: dict) -> dict:
    """Physical parameters (m1 = mu free) having the given values of J1, J2, M, delta, eps.

    Solving (2.6)'s definitions: m2 = M - mu, a1 from eps, a2 from delta, I2 from J2 and I1
    from J1.  For every mu these have the same reduced parameters (asserted in the test).
    """
    mass2 = reduced[M] - mu
    arm1 = (reduced[eps] + reduced[c1] * mass2) / mu
    arm2 = (reduced[delta] + reduced[c2] * arm1 * mu) / (reduced[c1] * mass2)
    inertia2 = reduced[J2] - mass2 * (arm2**2 - reduced[c2] ** 2)
    inertia1 = (
        reduced[J1]
        - inertia2
        - mu * arm1**2
        - mass2 * (arm2**2 + reduced[c1] ** 2 - reduced[c2] ** 2)
    )
    family = {m1: mu, m2: mass2, a1: arm1, a2: arm2, I1: inertia1, I2: inertia2}
    family.update({p: reduced[p] for p in (c1, c2, k1, k2, b1, b2)})
    return family


def random_point(rng: random.Random) -> tuple[dict, dict]:
    """Random rational reduced parameters and state; cos/sin phi rational via tan(phi/2)."""

    def q() -> sp.Rational:
        return sp.Rational(rng.randint(-40, 40), rng.randint(1, 9)) or sp.Rational(1, 3)

    reduced = {J1: abs(q()) + 5, J2: q(), M: abs(q()) + 1, delta: q(), eps: q()}
    reduced.update({c1: abs(q()) + 1, c2: abs(q()) + 1, k1: abs(q()), k2: abs(q())})
    reduced.update({b1: q(), b2: q()})
    w = q()
    state = {sp.cos(phi): (1 - w**2) / (1 + w**2), sp.sin(phi): 2 * w / (1 + w**2)}
    state.update({dphi: q(), ddphi: q(), v1: q()})
    return reduced, state


@pytest.mark.parametrize("route", ["route2", "route1"])
def test_depends_on_reduced_parameters_only(route, request):
    """Along the one-parameter family of physical sets with the same reduced values, v1'
    and both multipliers are constant in mu (checked exactly as functions of mu, at random
    rational values of the reduced parameters and the state)."""
    derivation = request.getfixturevalue(route)
    rng = random.Random(2018)
    K = field([mu], QQ, lex)[0]
    for _ in range(4):
        reduced, state = random_point(rng)
        family = physical_family(reduced)
        for target, definition in REDUCED_OF_PHYSICAL.items():
            assert sp.cancel(definition.xreplace(family) - reduced[target]) == 0
        for name in NAMES:
            expr = getattr(derivation, name).xreplace(state).xreplace(family)
            value = K.from_expr(expr)
            assert value.numer.degree() <= 0 and value.denom.degree() <= 0, name


def test_physical_parameters_not_in_the_family_do_change_the_result(route2):
    """Control for the test above: changing I1 alone (which changes J1) changes v1'."""
    reduced, state = random_point(random.Random(7))
    family = physical_family(reduced)
    family = {p: e.xreplace({mu: reduced[M] / 3}) for p, e in family.items()}
    base = route2.dv1.xreplace(state).xreplace(family)
    other = route2.dv1.xreplace(state).xreplace({**family, I1: family[I1] + 1})
    assert base.is_Rational and other.is_Rational
    assert base != other


# --- structure (2.5) ---------------------------------------------------------------------


@pytest.mark.parametrize("route", ["route2", "route1"])
def test_structure_2_5(route, request):
    """lambda_i = L2 v1^2 + L1 v1 + L0 with L2 free of phi', phi''; v1' is affine in v1."""
    derivation = request.getfixturevalue(route)
    for name in ("lambda1", "lambda2"):
        num, den = sp.fraction(sp.together(getattr(derivation, name)))
        assert not den.has(v1), name
        poly = sp.Poly(sp.expand(num), v1)
        assert poly.degree() == 2, name
        leading = poly.coeff_monomial(v1**2)
        assert leading != 0
        assert not (leading.has(dphi) or leading.has(ddphi) or den.has(dphi) or den.has(ddphi))
    num, den = sp.fraction(sp.together(derivation.dv1))
    assert not den.has(v1)
    assert sp.Poly(sp.expand(num), v1).degree() == 1


def test_expressions_use_only_the_shared_symbols(route2):
    allowed = {phi, dphi, ddphi, v1, *PHYSICAL}
    for name in NAMES:
        assert getattr(route2, name).free_symbols <= allowed, name


@pytest.mark.slow
def test_result_does_not_depend_on_the_heading():
    """Evaluating Kane's equations at psi = atan(4/3) instead of 0 gives the same result:
    the rotation invariance that justifies the default ``psi_value=0`` holds."""
    turned = derive_with_mechanics(psi_value=sp.atan(sp.Rational(4, 3)))
    default = derive_with_mechanics()
    for name in NAMES:
        assert same_on_circle(getattr(turned, name), getattr(default, name)), name
