"""``rollerracer plan``: a hinge motion that takes the racer to a target pose."""

from __future__ import annotations

import argparse
import math
import sys

from .common import add_problem_options, positive_float

HELP = "plan a hinge motion to a target pose and write it as a config that simulate replays"


def _numbers(count: tuple[int, ...]):
    """An argparse ``type``: comma-separated finite numbers, as many as one of ``count``."""

    def parse(text: str) -> tuple[float, ...]:
        try:
            values = tuple(float(v) for v in text.split(","))
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected numbers separated by commas, got "
                                             f"{text!r}") from None
        if len(values) not in count or not all(math.isfinite(v) for v in values):
            raise argparse.ArgumentTypeError(
                f"expected {' or '.join(map(str, count))} finite numbers, got {text!r}")
        return values

    return parse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``plan`` command."""
    parser = subparsers.add_parser(
        "plan",
        help=HELP,
        description="Find a schedule of gait segments (harmonic gaits for whole periods, then "
        "the hinge held still while the racer coasts) that takes the hinge P from the start "
        "pose to --to X,Y[,PSI] (lengths in the racer's units, PSI in rad), within 0.1 body "
        "length (c1 + c2) and 5 degrees, optionally ending at rest (below 0.05 body lengths "
        "per time unit; needs viscous friction), within the hinge's limits. A search over "
        "the gait primitives (exact per-period maps), then a shooting refinement on the full "
        "model; the replay of the written config is what is reported (docs/planning.md).",
        epilog="Example: rollerracer plan --preset toy_rolling --to 1.5,-0.9 --rest "
        "--out plan.toml && rollerracer simulate --config plan.toml",
    )
    add_problem_options(parser)
    group = parser.add_argument_group("plan")
    group.add_argument("--to", metavar="X,Y[,PSI]", type=_numbers((2, 3)), required=True,
                       help="the target pose of P (PSI: the heading, rad; default: free)")
    group.add_argument("--from", metavar="X,Y,PSI[,V]", dest="start", type=_numbers((3, 4)),
                       default=None, help="the start pose and speed v1 (default: the "
                       "problem's initial state)")
    group.add_argument("--rest", action="store_true", help="end at rest")
    group.add_argument("--phi-max", metavar="PHI", type=positive_float, default=0.8,
                       help="bound of |phi| in rad (default 0.8)")
    group.add_argument("--dphi-max", metavar="W", type=positive_float, default=5.0,
                       help="bound of |phi'| in rad per time unit (default 5)")
    group.add_argument("--max-torque", metavar="T", type=positive_float, default=None,
                       help="bound of the hinge torque (a servo's limit; default: none)")
    group.add_argument("--out", metavar="PLAN.toml", required=True,
                       help="write the plan as a configuration file")
    group.add_argument("--csv", metavar="MOTOR.csv", default=None,
                       help="also write t, phi, phi' and the hinge torque of the plan")
    group.add_argument("--rate", metavar="HZ", type=positive_float, default=100.0,
                       help="samples per time unit of --csv (default 100)")
    group.add_argument("--quiet", action="store_true", help="no progress lines")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Resolve the problem, plan, print where the replay ends, write the files."""
    from ..io import atomic_open, check_writable
    from ..planning.planner import Limits, Target, plan
    from .common import resolve_problem

    scenario = resolve_problem(args).scenario
    if args.start is not None:
        keys = ("x_0", "y_0", "psi_0", "v1_0")
        scenario = scenario.with_overrides(dict(zip(keys, args.start, strict=False)))
    check_writable(args.out)
    if args.csv:
        check_writable(args.csv)
    target = Target(*args.to)
    limits = Limits(args.phi_max, args.dphi_max, args.max_torque)

    def report(line: str) -> None:
        if not args.quiet:
            print(line, file=sys.stderr, flush=True)

    problem = plan(scenario, target, rest=args.rest, limits=limits, report=report)
    x, y, psi = problem.end
    heading = "" if problem.heading_error is None else \
        f", {math.degrees(problem.heading_error):.3g} degrees"
    print(f"replay ends at x = {x:.6g}, y = {y:.6g}, psi = {psi:.6g} rad after "
          f"{problem.scenario.t_end:.6g}: {problem.position_error:.3g} body lengths from the "
          f"target{heading}; speed {problem.end_speed:.3g} body lengths per time unit")
    print(f"hinge: max |phi| = {problem.max_phi:.4g} rad, max |phi'| = {problem.max_dphi:.4g}"
          + ("" if math.isnan(problem.max_torque) else
             f", max |torque| = {problem.max_torque:.4g}"))
    problem.scenario.save(args.out)
    print(f"wrote {args.out} ({len(problem.schedule.segments)} segments)")
    if args.csv:
        names, values = problem.motor_table(args.rate)
        with atomic_open(args.csv) as fh:
            fh.write(",".join(names) + "\n")
            for row in values:
                fh.write(",".join(repr(float(v)) for v in row) + "\n")
        print(f"wrote {args.csv} ({len(values)} rows at {args.rate:g} per time unit)")
    return 0
