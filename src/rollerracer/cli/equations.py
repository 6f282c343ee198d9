"""``rollerracer equations``: print the derived reduced equation and multipliers."""

from __future__ import annotations

import argparse

# reads stored data; SymPy is not imported
from ..symbolic.printing import FORMS, latex_document, printed_form
from . import UsageError

HELP = "print the derived reduced equation (2.6) and the multipliers (2.5)"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``equations`` command."""
    parser = subparsers.add_parser(
        "equations",
        help=HELP,
        description="Print the reduced equation v1' = (A - C) v1 - B + D with A, B, C, D as "
        "functions of phi, phi', phi'', and the multipliers lambda_i = Lambda_i2 v1^2 + "
        "Lambda_i1 v1 + Lambda_i0, in the paper's reduced parameters, as derived by the "
        "package (stored when the numeric code was generated: no derivation runs here). "
        "S1 = c1 cos(phi) + c2, S2 = c1 + c2 cos(phi), G = J1 sin(phi)^2 + M S1^2. "
        "In Python, rollerracer.symbolic.printing.sympy_expressions() returns the same "
        "equations as a dict of SymPy expressions (name -> expression).",
        epilog="Examples: rollerracer equations --form latex; rollerracer equations "
        "--standalone --out equations.tex && pdflatex equations.tex; rollerracer equations "
        "--form sympy --out equations.py",
    )
    parser.add_argument(
        "--form", metavar="FORM", default=None,
        help=f"output form, one of {', '.join(FORMS)} (default: text, or latex with "
        "--standalone); latex is the body of amsmath's align*; python is code that evaluates "
        "v1' (dv1), lambda1 and lambda2 with sin and cos of math or numpy; sympy is Python "
        "code defining them as SymPy expressions in real symbols (each right-hand side is "
        "read back by sympy.parse_expr)",
    )  # fmt: skip
    parser.add_argument(
        "--standalone", action="store_true",
        help="write the latex form as a complete document (article, amsmath) that pdflatex "
        "compiles",
    )  # fmt: skip
    parser.add_argument(
        "--out", metavar="FILE",
        help="write to FILE (atomically) instead of printing, e.g. equations.tex",
    )  # fmt: skip
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print or write the stored form (an unknown form raises InvalidParameterError listing
    them)."""
    form = args.form or ("latex" if args.standalone else "text")
    if args.standalone and form != "latex":
        raise UsageError(f"--standalone writes a LaTeX document: it needs --form latex, "
                         f"got --form {form}")  # fmt: skip
    text = latex_document() if args.standalone else printed_form(form)
    if args.out is None:
        print(text, end="")
        return 0
    from ..io import atomic_open

    with atomic_open(args.out) as fh:
        fh.write(text)
    print(f"wrote {args.out}")
    return 0
