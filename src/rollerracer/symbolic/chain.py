"""Derivation of the equations of a wheeled chain of N platforms (issue 19), for any N.

Route.  From the positions of the parts of the chain (:mod:`rollerracer.chain`), in the
*absolute* coordinates q = (x, y, theta_1 .. theta_N, chi_1 .. chi_R) -- the point s = 0 of
platform 1, the platforms' headings, the rotors' angles relative to their platforms --
SymPy builds

* the kinetic energy T = sum m_i |v_Ai|^2 / 2 + I_i theta_i'^2 / 2 + sum_r (J_r theta_p' chi'
  + J_r chi'^2 / 2), velocities obtained by differentiating the positions, and from it the
  mass matrix M(q) = d^2 T / dq'^2 and the velocity terms h = (d(M q')/dq) q' - dT/dq, so that
  Lagrange's equations read M q'' + h = Q;
* the knife-edge constraint of every wheel pair, a_i(q) q' = n_i . v_Ci = 0 (so its
  multiplier is the lateral force on the pair along n_i), and the term (d(a_i q')/dq) q' of
  its time derivative;
* the viscous friction of the wheels (the racer's Rayleigh function, pair by pair): R =
  sum_i k_i ((tau_i . v_Ci)^2 + b_i^2 theta_i'^2) = q'^T D q' / 2, the force -D q' and the
  dissipated power 2R = q'^T D q'.

Parameter values are symbols (per platform: mass, inertia, front, rear, wheel, com, k =
kappa / wheel_radius^2, half-track b; per rotor: J), so the structure depends only on N and
on which platforms carry rotors (:attr:`rollerracer.chain.Chain.shape`), and one derivation
serves every chain of that shape.  The kinds of the joints (prescribed, torque, passive) do
not enter here at all: the joint angles phi_i = theta_(i+1) - theta_i, the prescribed ones,
the multipliers and the joint torques are handled numerically at run time
(:mod:`rollerracer.model.chain` solves the linear KKT system of M, the constraint rows and the
prescribed rows at each step).  That keeps the symbolic size mild: every entry is a short sum
of products of sines and cosines of the headings, and nothing is ever inverted symbolically.

:func:`generate_source` writes the result as plain numpy code (common subexpressions shared,
as :mod:`.codegen` does for the racer); the model caches that text per shape, so a later run
of a known shape never imports SymPy.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # SymPy is imported only when a shape is derived: a cached run never needs it
    import sympy as sp

__all__ = ["ChainDerivation", "derive_chain", "generate_source", "PLATFORM_PARAMETERS",
           "ROTOR_PARAMETERS", "DERIVATION_VERSION"]

#: the symbols of one platform, in the order of the parameter vector
PLATFORM_PARAMETERS = ("m", "I", "front", "rear", "wheel", "com", "k", "b")
#: the symbols of one rotor
ROTOR_PARAMETERS = ("J",)
#: changes whenever the derivation or the printed code changes (the caches key on it)
DERIVATION_VERSION = 2


@dataclass(frozen=True)
class ChainDerivation:
    """The derived structure of one chain shape, in absolute coordinates.

    ``q``, ``dq``: the coordinate and velocity symbols; ``parameters``: the parameter symbols
    in the order of the numeric parameter vector; ``cos_sin``: the symbols (c_i, s_i) that
    stand for (cos theta_i, sin theta_i) in every expression; ``T``; ``M`` (n x n); ``h`` (n); ``A``
    (N x n, the constraint rows); ``a_bias`` (N, the velocity terms of d(A q')/dt); ``D``
    (n x n, R = q'^T D q' / 2).
    """

    n_platforms: int
    rotors: tuple[int, ...]
    q: tuple[sp.Symbol, ...]
    dq: tuple[sp.Symbol, ...]
    parameters: tuple[sp.Symbol, ...]
    cos_sin: tuple[tuple[sp.Symbol, sp.Symbol], ...]
    T: sp.Expr
    M: sp.Matrix
    h: sp.Matrix
    A: sp.Matrix
    a_bias: sp.Matrix
    D: sp.Matrix


def _platform_symbols(i: int) -> dict[str, sp.Symbol]:
    import sympy as sp

    return {name: sp.Symbol(f"{name}_{i}", real=True) for name in PLATFORM_PARAMETERS}


@functools.cache
def derive_chain(n_platforms: int, rotors: tuple[int, ...] = ()) -> ChainDerivation:
    """Derive the structure of a chain of ``n_platforms`` with rotors on the platforms
    ``rotors`` (1-based numbers; cached per shape in the process).

    The arithmetic runs in SymPy's sparse polynomial ring over the rationals, with cos theta_i
    and sin theta_i as the generators c_i, s_i (d/dtheta_i = -s_i d/dc_i + c_i d/ds_i), which
    is orders of magnitude faster than differentiating expression trees; the results are
    polynomials in (c, s, q', parameters).
    """
    import sympy as sp
    from sympy import QQ
    from sympy.polys.rings import ring

    n = int(n_platforms)
    x, y = sp.symbols("x y", real=True)
    theta = sp.symbols(f"theta_1:{n + 1}", real=True)
    chi = sp.symbols(f"chi_1:{len(rotors) + 1}", real=True)
    q = (x, y, *theta, *chi)
    dq = tuple(sp.Symbol(f"d{s.name}", real=True) for s in q)
    cos_sin = tuple((sp.Symbol(f"c_{i}", real=True), sp.Symbol(f"s_{i}", real=True))
                    for i in range(1, n + 1))
    par = [_platform_symbols(i) for i in range(1, n + 1)]
    rotor_inertia = [sp.Symbol(f"J_{r}", real=True) for r in range(1, len(rotors) + 1)]
    parameters = tuple(p[name] for p in par for name in PLATFORM_PARAMETERS) + \
        tuple(rotor_inertia)
    generators = [g for pair in cos_sin for g in pair] + list(dq) + list(parameters)
    _, *elements = ring(generators, QQ)
    gen = dict(zip(generators, elements, strict=True))
    C = [gen[c] for c, _ in cos_sin]
    S = [gen[s] for _, s in cos_sin]
    DQ = [gen[v] for v in dq]
    P = [{name: gen[symbol] for name, symbol in p.items()} for p in par]
    J = [gen[j] for j in rotor_inertia]

    def d_theta(f, j: int):
        return -S[j] * f.diff(C[j]) + C[j] * f.diff(S[j])

    def rate(f):
        """df/dt along q' (f depends on q only through the headings)."""
        return sum((d_theta(f, j) * DQ[2 + j] for j in range(n)), f.ring.zero)

    tau = [(C[i], S[i]) for i in range(n)]
    normal = [(-S[i], C[i]) for i in range(n)]
    # the position of O_i relative to (x, y): O_(i+1) + front_(i+1) tau_(i+1) = O_i + rear_i tau_i
    offsets = [(C[0].ring.zero, C[0].ring.zero)]
    for i in range(1, n):
        rear, front = P[i - 1]["rear"], P[i]["front"]
        offsets.append(tuple(offsets[-1][k] + rear * tau[i - 1][k] - front * tau[i][k]
                             for k in range(2)))

    def velocity(i: int, s):
        """Velocity of the point s of platform i: (x', y') + d(offset + s tau_i)/dt."""
        return tuple(DQ[k] + rate(offsets[i][k] + s * tau[i][k]) for k in range(2))

    def dot(a, b):
        return a[0] * b[0] + a[1] * b[1]

    half = QQ(1, 2)
    T = C[0].ring.zero
    R = C[0].ring.zero
    constraint_rows = []
    for i in range(n):
        p = P[i]
        vA = velocity(i, p["com"])
        T += half * p["m"] * dot(vA, vA) + half * p["I"] * DQ[2 + i] ** 2
        vC = velocity(i, p["wheel"])
        R += p["k"] * (dot(tau[i], vC) ** 2 + p["b"] ** 2 * DQ[2 + i] ** 2)
        constraint_rows.append(dot(normal[i], vC))
    for r, host in enumerate(rotors):
        dchi, dhost = DQ[2 + n + r], DQ[2 + host - 1]
        T += J[r] * dhost * dchi + half * J[r] * dchi**2
    size = len(q)
    momentum = [T.diff(v) for v in DQ]  # M q' (T is quadratic in q')
    M = [[momentum[a].diff(DQ[b]) for b in range(size)] for a in range(size)]
    # h = (d(M q')/dq) q' - dT/dq; T depends on q only through the headings
    dT = [T.ring.zero] * 2 + [d_theta(T, j) for j in range(n)] + [T.ring.zero] * len(rotors)
    h = [rate(momentum[a]) - dT[a] for a in range(size)]
    A = [[f.diff(DQ[b]) for b in range(size)] for f in constraint_rows]
    a_bias = [rate(f) for f in constraint_rows]
    gradient = [R.diff(v) for v in DQ]
    D = [[gradient[a].diff(DQ[b]) for b in range(size)] for a in range(size)]

    # reduce modulo cos^2 + sin^2 = 1 (a Groebner basis: the leading terms are coprime), so
    # that every output is in one normal form with fewer terms
    circle = [C[i] ** 2 + S[i] ** 2 - 1 for i in range(n)]

    def expr(element):
        return element.rem(circle).as_expr() if n else element.as_expr()

    def matrix(rows):
        return sp.Matrix([[expr(e) for e in row] for row in rows])

    return ChainDerivation(n, tuple(rotors), q, dq, parameters, cos_sin, expr(T),
                           matrix(M), sp.Matrix([expr(e) for e in h]), matrix(A),
                           sp.Matrix([expr(e) for e in a_bias]), matrix(D))


def generate_source(n_platforms: int, rotors: tuple[int, ...] = ()) -> str:
    """The numpy source of one shape's three functions (q, dq absolute, p the parameter
    vector): ``coefficients(p) -> k`` (every parameter combination, computed once per chain),
    ``constraints(q, k) -> A`` and ``dynamics(q, dq, k) -> (M, h, a_bias, D)``.

    Each output is split into monomials of the state (cos, sin of the headings and the
    velocities) with coefficients that depend on the parameters alone, as the racer's
    generated code is: a step then evaluates short sums of monomials times numbers."""
    import sympy as sp

    d = derive_chain(n_platforms, tuple(rotors))
    n, k = len(d.q), d.n_platforms
    header = [
        f'"""Derived structure of a chain of {k} platform(s) with rotors on {list(d.rotors)}.',
        "",
        "GENERATED by rollerracer.symbolic.chain (derivation version "
        f'{DERIVATION_VERSION}): do not edit."""',
        "",
        "import math",
        "",
        "import numpy",
        "",
        f"N_COORDINATES = {n}",
        f"N_PLATFORMS = {k}",
        f"PARAMETERS = {tuple(s.name for s in d.parameters)!r}",
    ]
    constraints = [("A", (a, b), d.A[a, b]) for a in range(k) for b in range(n)]
    dynamics = ([("M", (a, b), d.M[a, b]) for a in range(n) for b in range(n)]
                + [("h", (a,), d.h[a]) for a in range(n)]
                + [("a_bias", (a,), d.a_bias[a]) for a in range(k)]
                + [("D", (a, b), d.D[a, b]) for a in range(n) for b in range(n)])
    state = [g for pair in d.cos_sin for g in pair] + list(d.dq)
    combinations: dict[sp.Expr, sp.Symbol] = {}

    def split(outputs):
        out = []
        for name, index, expression in outputs:
            if expression == 0:
                continue
            total = sp.Integer(0)
            for monomial, coefficient in sp.Poly(expression, *state).terms():
                symbol = combinations.setdefault(coefficient,
                                                 sp.Symbol(f"k[{len(combinations)}]"))
                total += symbol * sp.Mul(*(g**e for g, e in zip(state, monomial, strict=True)))
            out.append((name, index, total))
        return out

    constraints, dynamics = split(constraints), split(dynamics)
    shapes = {"A": (k, n), "M": (n, n), "h": (n,), "a_bias": (k,), "D": (n, n)}
    functions = [
        _coefficient_function(d, combinations),
        _function(d, "constraints", "q, k", False, constraints, shapes,
                  "A: the constraint rows (n_i . v_Ci = A q')"),
        _function(d, "dynamics", "q, dq, k", True, dynamics, shapes,
                  "(M, h, a_bias, D): M q'' + h = Q, d(A q')/dt = A q'' + a_bias, "
                  "R = q'^T D q' / 2"),
    ]
    return "\n".join(header) + "\n\n\n" + "\n\n\n".join(functions)


def _coefficient_function(d: ChainDerivation, combinations: dict) -> str:
    import sympy as sp
    from sympy.printing.numpy import NumPyPrinter

    expressions = list(combinations)
    replacements, reduced = sp.cse(expressions, symbols=sp.numbered_symbols("w"))
    printer = NumPyPrinter({"fully_qualified_modules": True})
    used = set().union(*(e.free_symbols for e in expressions)) if expressions else set()
    lines = ["def coefficients(p):",
             '    """The parameter combinations k of the other functions, from the parameter '
             'vector."""']
    lines += [f"    {s.name} = p[{i}]" for i, s in enumerate(d.parameters) if s in used]
    for symbol, expression in replacements:
        lines.append(f"    {symbol} = {_print(printer, expression)}")
    lines.append(f"    k = numpy.zeros({len(expressions)})")
    lines += [f"    k[{i}] = {_print(printer, e)}" for i, e in enumerate(reduced)]
    lines.append("    return k")
    return "\n".join(lines) + "\n"


def _function(d: ChainDerivation, name: str, arguments: str, velocities: bool,
              outputs: list, shapes: dict, doc: str) -> str:
    import sympy as sp
    from sympy.printing.numpy import NumPyPrinter

    names = list(dict.fromkeys(o[0] for o in outputs)) or ["A"]
    replacements, reduced = sp.cse([o[2] for o in outputs], symbols=sp.numbered_symbols("w"))
    printer = NumPyPrinter({"fully_qualified_modules": True})
    used = set().union(*(o[2].free_symbols for o in outputs)) if outputs else set()
    lines = [f"def {name}({arguments}):", f'    """{doc}."""']
    for i, (c, s) in enumerate(d.cos_sin):
        if c in used or s in used:
            lines += [f"    {c.name} = math.cos(q[{2 + i}])",
                      f"    {s.name} = math.sin(q[{2 + i}])"]
    if velocities:
        lines += [f"    {s.name} = dq[{i}]" for i, s in enumerate(d.dq) if s in used]
    for symbol, expression in replacements:
        lines.append(f"    {symbol} = {_print(printer, expression)}")
    lines += [f"    {out} = numpy.zeros({shapes[out]!r})" for out in shapes
              if out in names or name == "dynamics" and out != "A"]
    for (out, index, _), expression in zip(outputs, reduced, strict=True):
        where = ", ".join(map(str, index))
        lines.append(f"    {out}[{where}] = {_print(printer, expression)}")
    returned = ["A"] if name == "constraints" else ["M", "h", "a_bias", "D"]
    lines.append(f"    return {', '.join(returned)}")
    return "\n".join(lines) + "\n"


def _print(printer, expression: sp.Expr) -> str:
    # scalar code: math's sin and cos are faster than numpy's on Python floats
    return printer.doprint(expression).replace("numpy.sin(", "math.sin(").replace(
        "numpy.cos(", "math.cos(")
