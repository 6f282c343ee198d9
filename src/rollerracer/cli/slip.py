"""``rollerracer slip``: the first time a wheel pair cannot keep rolling without slipping."""

from __future__ import annotations

import argparse
import json

from ..errors import InvalidParameterError
from ..friction import Coulomb
from .common import (
    add_friction_options,
    add_problem_options,
    angle_initial,
    format_number,
    positive_int,
    problem_echo,
    resolve_problem,
    with_floor,
)

HELP = "find the first time a wheel pair would need more than mu N to roll without slipping"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``slip`` command."""
    parser = subparsers.add_parser(
        "slip",
        help=HELP,
        description="Simulate the problem and report the first time |lambda_i| > mu N_i for a "
        "wheel pair i (lambda1, lambda2: the lateral reactions of the knife-edge constraints), "
        "which pair slips first, and the force and the limit there; or 'no slip before "
        "t_end'. Also the margin max F_i/(mu N_i) over the run, the mu needed never to slip "
        "over the run and, with viscous friction, the mu needed on the periodic attractor "
        "for ever (from one period of it). With --rolling-friction the total horizontal "
        "force on each pair (lateral reaction and the viscous force along the wheels) is "
        "compared instead.",
        epilog="Example: rollerracer slip --preset fig3 --mu 0.5 --normal-loads 15 15 --t-end 200",
    )
    add_problem_options(parser)
    group = parser.add_argument_group("slip condition and output")
    add_friction_options(group, mu_required=True)
    group.add_argument(
        "--rolling-friction", action="store_true",
        help="compare the total horizontal contact force of each pair (lateral reaction and "
        "viscous force along the wheels) with mu N, not the lateral reaction alone",
    )  # fmt: skip
    group.add_argument(
        "--samples", metavar="N", type=positive_int(2), default=None,
        help="samples of the run scanned for the first crossing, which is then located by "
        "root finding (default: max(2001, 256 per period))",
    )  # fmt: skip
    group.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Resolve the problem, find the onset and the margins, print them."""
    from ..analysis.slip import floor_of_scenario, slip_report

    problem = resolve_problem(args)
    if args.normal_loads is None and problem.physical is None:
        raise InvalidParameterError(
            f"give --normal-loads N1 N2: preset {problem.name!r} has reduced parameters "
            "only, and the loads from the masses and g need physical ones (the 'toy' "
            "preset has them)"
        )
    problem = with_floor(problem, args)
    mu, loads = floor_of_scenario(problem.scenario)
    loads = list(loads)
    report = slip_report(problem.scenario, include_rolling_friction=args.rolling_friction,
                         samples=args.samples)  # a torque control is refused by the library
    onset = report.onset
    if args.json:
        data = {
            "preset": problem.name,
            **problem_echo(problem),
            "mu": args.mu,
            "normal_loads": loads,
            "include_rolling_friction": args.rolling_friction,
            "slip": None if onset is None else onset.as_dict(),
            "margin": report.margin,
            "margin_pair": report.margin_pair,
            "margin_time": report.margin_time,
            "mu_needed": report.mu_needed,
            "mu_needed_attractor": report.mu_needed_attractor,
        }
        data["continued"] = None
        if problem.physical is not None:
            data["continued"] = _continued(problem, args.mu, loads).as_dict()
        print(json.dumps(data, indent=2, allow_nan=False))
        return 0
    fmt = format_number
    force = "|F_i|" if args.rolling_friction else "|lambda_i|"
    if onset is None:
        print(f"no slip before t_end = {fmt(problem.t_end)}")
    else:
        i = onset.pair
        what = f"|F{i}|" if args.rolling_friction else f"|lambda{i}|"
        print(f"slip onset: t = {fmt(onset.t)} on wheel pair {i}")
        print(
            f"  {what} = {fmt(onset.force)}, mu N{i} = {fmt(onset.limit)} "
            f"(mu = {fmt(onset.mu)}, N{i} = {fmt(onset.normal_loads[i - 1])})"
        )
        print(
            f"  there: lambda1 = {fmt(onset.lambda1)}, lambda2 = {fmt(onset.lambda2)}, "
            f"v1 = {fmt(onset.v1)}"
        )
    print(
        f"margin: max {force}/(mu N_i) = {fmt(report.margin)} on pair {report.margin_pair} "
        f"at t = {fmt(report.margin_time)} (it slips when > 1)"
    )
    print(f"mu needed never to slip over [0, {fmt(problem.t_end)}]: {fmt(report.mu_needed)}")
    if report.mu_needed_attractor is None:
        print("mu needed for ever: none suffices without friction (the speed and the "
              "reactions grow without bound)")  # fmt: skip
    else:
        print(f"mu needed for ever on the periodic attractor (one period of it): "
              f"{fmt(report.mu_needed_attractor)}")  # fmt: skip
    if problem.physical is None:
        print("continued run: not computed (skidding needs physical parameters; this preset "
              "has reduced ones only; the 'toy' preset has them)")  # fmt: skip
    elif onset is not None:
        c = _continued(problem, args.mu, loads)
        print(f"continued run with skidding over [0, {fmt(c.t_end)}]:")
        print(f"  time slipping: pair 1 {fmt(100 * c.slip_fraction_1)} %, pair 2 "
              f"{fmt(100 * c.slip_fraction_2)} %, either {fmt(100 * c.slip_fraction_any)} %"
              f"  ({c.switches} mode switches, at most {c.max_switches_per_period} per period)")
        print(f"  distance of the hinge: {fmt(c.distance_skidding)} against "
              f"{fmt(c.distance_ideal)} ideal (lost {fmt(c.distance_lost)})")
        print(f"  v1 at t_end: {fmt(c.v1_skidding)} against {fmt(c.v1_ideal)} ideal")
        print(f"  energy dissipated by skidding: {fmt(c.skid_dissipation)} of the hinge work "
              f"{fmt(c.hinge_work_skidding)}")  # fmt: skip
    print(f"problem: {problem_echo(problem)['provenance']}")
    return 0


def _continued(problem, mu, loads):
    from ..analysis.skidding import continued_run

    friction = Coulomb(mu, normal_loads=tuple(loads))
    return continued_run(
        problem.physical, problem.control, problem.t_end, friction, **angle_initial(problem)
    )
