"""Generate ``rollerracer/model/_generated_sens.py``: the variational equations of a run.

The state of a prescribed-angle run is (v1, psi, x, y) with

    v1'  = f(phi, phi', phi'', v1; J1, J2, M, c1, c2, delta, eps, k1, k2, b1, b2)   (2.6)
    psi' = omega = -(v1 sin phi + c2 phi') / (c1 cos phi + c2)
    x'   = v1 cos psi - v2 sin psi,   y' = v1 sin psi + v2 cos psi,   v2 = -c1 omega.

``f`` is the derived v1' itself: the monomial structure that :mod:`.codegen` writes into
``_generated.py`` (route 1, reduced), summed back into one expression.  This module
differentiates the right-hand side with SymPy with respect to the state, to the reduced
parameters and to the control inputs (phi, phi', phi''), and prints the Jacobian as numpy
code; it does the same for the map from the physical parameters (masses, lengths, central
moments, half-tracks, wheel radii, kappa) to the reduced ones, whose formulas are
:data:`rollerracer.symbolic.symbols.REDUCED_OF_PHYSICAL` with k_i = kappa_i / h_i**2.
Nothing of the variational equations is typed in by hand.

Run ``python -m rollerracer.symbolic.variational`` after changing the derivation;
``tests/symbolic/test_variational.py`` regenerates the source and checks that the committed
module is identical (a slow test: the derivation takes about a minute).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import sympy as sp
from sympy.printing.numpy import NumPyPrinter

from .symbols import (
    PHYSICAL,
    REDUCED,
    REDUCED_OF_PHYSICAL,
    c1,
    c2,
    ddphi,
    dphi,
    k1,
    k2,
    phi,
    v1,
)

__all__ = ["rhs_expressions", "generate_source", "generated_path", "main"]

psi = sp.Symbol("psi", real=True)
x, y = sp.symbols("x y", real=True)
h1, h2 = sp.symbols("h1 h2", positive=True)
kappa1, kappa2 = sp.symbols("kappa1 kappa2", nonnegative=True)

#: the integrated state and the control inputs, in the order of the generated Jacobian
STATE = (v1, psi, x, y)
INPUTS = (phi, dphi, ddphi)
#: the physical parameters in the order of the generated d(reduced)/d(physical)
PHYSICAL_ALL = (*PHYSICAL[:10], h1, h2, kappa1, kappa2)

HEADER = '''"""Variational equations of a run as numpy code. GENERATED FILE: do not edit.

Written by ``python -m rollerracer.symbolic.variational`` from the derived v1' of (2.6) (the
structure of ``_generated.py``) and the kinematics of the constraints.  ``rhs_jacobian``
returns the right-hand side F of the state (v1, psi, x, y) and, row by row (F_v1, F_psi, F_x,
F_y), its partial derivatives with respect to the columns ``JACOBIAN_COLUMNS``: the state,
the reduced parameters, then (phi, dphi, ddphi).  ``reduced_jacobian`` returns, row by row
for ``REDUCED_NAMES``, the derivatives of the reduced parameters with respect to
``PHYSICAL_NAMES``.  Both take scalars.
"""

# ruff: noqa: E501

import numpy
'''


def rhs_expressions(dv1_structure: dict | None = None) -> tuple[sp.Expr, ...]:
    """The right-hand side (v1', psi', x', y') as SymPy expressions.

    ``dv1_structure`` is the monomial structure of v1' (the ``dv1`` of
    :func:`rollerracer.symbolic.codegen.reduced_equations`, derived when not given).
    """
    if dv1_structure is None:
        from .codegen import reduced_equations

        dv1_structure = reduced_equations().dv1
    f_v1 = sum(
        (coefficient * v1**i * dphi**j * ddphi**k
         for (i, j, k), coefficient in sorted(dv1_structure.items(), reverse=True)),
        sp.Integer(0),
    )
    omega = -(v1 * sp.sin(phi) + c2 * dphi) / (c1 * sp.cos(phi) + c2)
    v2 = -c1 * omega
    return (
        f_v1,
        omega,
        v1 * sp.cos(psi) - v2 * sp.sin(psi),
        v1 * sp.sin(psi) + v2 * sp.cos(psi),
    )


def reduced_of_physical() -> tuple[sp.Expr, ...]:
    """The reduced parameters (in the order of ``REDUCED``) as functions of ``PHYSICAL_ALL``."""
    formulas = {**REDUCED_OF_PHYSICAL, k1: kappa1 / h1**2, k2: kappa2 / h2**2}
    return tuple(formulas.get(symbol, symbol) for symbol in REDUCED)


def _printed(name: str, arguments: tuple[sp.Symbol, ...], entries: list[sp.Expr],
             doc: str) -> list[str]:
    """One numpy function returning ``entries`` (common subexpressions shared)."""
    replacements, reduced = sp.cse(entries, symbols=sp.numbered_symbols("x"))
    printer = NumPyPrinter({"fully_qualified_modules": True})
    lines = [
        f"def {name}({', '.join(s.name for s in arguments)}):",
        f'    """{doc}"""',
    ]
    lines += [f"    {symbol} = {printer.doprint(e)}" for symbol, e in replacements]
    lines.append("    return (")
    lines += [f"        {printer.doprint(e) if e != 0 else '0.0'}," for e in reduced]
    lines.append("    )")
    return lines


def generate_source(dv1_structure: dict | None = None) -> str:
    """The full text of ``_generated_sens.py`` (runs the derivation unless given v1')."""
    rhs = rhs_expressions(dv1_structure)
    columns = (*STATE, *REDUCED, *INPUTS)
    entries = list(rhs)
    for row in rhs:
        entries += [sp.diff(row, column) for column in columns]
    reduced = reduced_of_physical()
    physical_entries = [sp.diff(r, p) for r in reduced for p in PHYSICAL_ALL]
    names = lambda symbols: tuple(s.name for s in symbols)  # noqa: E731
    parts = [
        HEADER.rstrip(),
        "",
        f"STATE_NAMES = {names(STATE)!r}",
        f"JACOBIAN_COLUMNS = {names(columns)!r}",
        f"REDUCED_NAMES = {names(REDUCED)!r}",
        f"PHYSICAL_NAMES = {names(PHYSICAL_ALL)!r}",
        "",
        "",
        *_printed(
            "rhs_jacobian", (*STATE, *INPUTS, *REDUCED), entries,
            "(F_v1, F_psi, F_x, F_y, then dF/dJACOBIAN_COLUMNS row by row) at one instant.",
        ),
        "",
        "",
        *_printed(
            "reduced_jacobian", PHYSICAL_ALL, physical_entries,
            "d(REDUCED_NAMES)/d(PHYSICAL_NAMES), row by row.",
        ),
    ]
    return "\n".join(parts) + "\n"


def generated_path() -> Path:
    """Where the committed generated module lives."""
    return Path(__file__).resolve().parent.parent / "model" / "_generated_sens.py"


def main(argv: list[str] | None = None) -> None:
    """Write (or with --check, compare) ``model/_generated_sens.py``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if the file differs")
    args = parser.parse_args(argv)
    path, text = generated_path(), generate_source()
    if args.check:
        if not path.exists() or path.read_text() != text:
            raise SystemExit(f"{path.name} out of date; run python -m {__spec__.name}")
        return
    tmp = path.with_suffix(".tmp")
    tmp.write_text(text)
    tmp.replace(path)


if __name__ == "__main__":
    main()
