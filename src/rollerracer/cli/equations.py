"""``rollerracer equations``: print the derived reduced equation and multipliers."""

from __future__ import annotations

import argparse

from ..symbolic.printing import FORMS, printed_form  # reads stored data; SymPy is not imported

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
        "S1 = c1 cos(phi) + c2, S2 = c1 + c2 cos(phi), G = J1 sin(phi)^2 + M S1^2.",
        epilog="Example: rollerracer equations --form latex",
    )
    parser.add_argument(
        "--form", metavar="FORM", default="text",
        help=f"output form, one of {', '.join(FORMS)} (default: text); the python form is "
        "code that evaluates v1' (dv1), lambda1 and lambda2",
    )  # fmt: skip
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the stored form (an unknown form raises InvalidParameterError listing them)."""
    print(printed_form(args.form), end="")
    return 0
