"""``rollerracer export``: write a physical scenario as a model of another simulator (MJCF)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import OutputError
from ..io import check_writable
from .common import (
    add_friction_options,
    add_problem_options,
    positive_float,
    resolve_problem,
    with_floor,
)

HELP = "write a physical racer as an MJCF model for MuJoCo, with its gait beside it"

FORMATS = ("mjcf",)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``export`` command."""
    from ..export import mjcf

    parser = subparsers.add_parser(
        "export",
        help=HELP,
        description="Write the MJCF model of a physical scenario (two platforms with their "
        "masses and central moments, the hinge driven by a position actuator or a motor, four "
        "wheels on hinge joints, the floor, gravity and friction) and, beside it, the gait as "
        "the actuator's input sampled at --rate (NAME.reference.csv). Needs a physical "
        "preset such as toy; see docs/mujoco.md.",
        epilog="Example: rollerracer export --preset toy --format mjcf --out racer.xml",
    )
    add_problem_options(parser)
    add_friction_options(parser.add_argument_group(
        "floor", f"the friction coefficient of the contacts (default {mjcf.DEFAULT_FRICTION}) "
        f"and gravity (default {mjcf.DEFAULT_GRAVITY} m/s^2)"))
    group = parser.add_argument_group("output")
    group.add_argument("--format", choices=FORMATS, default="mjcf",
                       help="model format (default: mjcf)")
    group.add_argument("--out", metavar="FILE.xml", type=Path, required=True,
                       help="the model file; the reference goes to FILE.reference.csv")
    group.add_argument(
        "--rate", metavar="HZ", type=positive_float, default=mjcf.REFERENCE_RATE,
        help=f"samples per second of the reference (default: {mjcf.REFERENCE_RATE:g})")
    group.add_argument(
        "--timestep", metavar="S", type=positive_float, default=mjcf.Options().timestep,
        help=f"MuJoCo's timestep (default: {mjcf.Options().timestep:g} s)")
    group.add_argument(
        "--integrator", choices=mjcf.INTEGRATORS, default=mjcf.Options().integrator,
        help=f"MuJoCo's integrator (default: {mjcf.Options().integrator})")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Resolve the problem, write the model and its reference."""
    from ..export import mjcf

    if args.out.suffix.lower() != ".xml":
        raise OutputError(f"cannot write {str(args.out)!r}: an MJCF model is a .xml file")
    problem = with_floor(resolve_problem(args), args)
    check_writable(args.out)
    options = mjcf.Options(timestep=args.timestep, integrator=args.integrator)
    model, table = mjcf.write(problem.scenario, args.out, options, rate=args.rate)
    print(f"wrote {model} and {table}")
    return 0
