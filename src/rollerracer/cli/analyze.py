"""``rollerracer analyze``: the asymptotic theory of one problem, as a table or JSON."""

from __future__ import annotations

import argparse
import json
import math

from ..engines.periodic import DEFAULT_MAX_WORK
from ..errors import InvalidParameterError
from .common import (
    add_budget_options,
    add_friction_options,
    add_problem_options,
    budget_options,
    format_number,
    friction_from_args,
    positive_int,
    problem_echo,
    resolve_problem,
    with_floor,
)

HELP = "asymptotic theory of one problem: speed-up, periodic attractor, planar motion, turns"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``analyze`` command."""
    parser = subparsers.add_parser(
        "analyze",
        help=HELP,
        description="Compute, from one period of the control (no long integration), the "
        "asymptotic quantities of the problem. Without friction: the speed gain per period "
        "(Proposition 1), the mean acceleration, <G1> and the class of omega, and the turn "
        "times up to t_end. With viscous friction: the Floquet multiplier, the periodic "
        "solution Q (Proposition 2) and its mean, min and max, the rigid motion of one "
        "period on the attractor and the radius of its circle. The motion is classified as "
        "directed, turning or bounded from the period-start points. 'At phase 0' means at "
        "the period starts t = nT of the control. See docs/analysis.md.",
        epilog="Example: rollerracer analyze --preset fig6 --json",
    )
    add_problem_options(parser)
    parser.add_argument(
        "--json", action="store_true",
        help="print one JSON object (keys of the other regime are null) instead of a table",
    )  # fmt: skip
    budgets = parser.add_argument_group(
        "work budgets", "Every stage of the analysis is refused before it starts when it would "
        "exceed these (the error names the option to raise).")
    add_budget_options(budgets, {"max_periods": "the analysis' own, quoted when exceeded",
                                 "max_work": f"{DEFAULT_MAX_WORK:.0e}"})
    skid = parser.add_argument_group(
        "skidding",
        "With --mu, also what becomes of the speed-up when the wheel pairs skid (Coulomb "
        "friction; needs physical parameters, e.g. --preset toy): a terminal speed, or the "
        "growth law, from --periods periods of the stick/slip motion (docs/skidding.md).",
    )
    add_friction_options(skid)
    skid.add_argument(
        "--periods", metavar="N", type=positive_int(10), default=300,
        help="periods of the stick/slip run behind the skidding answer (default: 300)",
    )  # fmt: skip
    parser.set_defaults(func=run)


def _format(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        if not value:
            return "(none)"
        return ", ".join(format_number(v) for v in value)
    return format_number(value)


def _finite(value):
    """JSON-ready: non-finite floats (an unlimited torque_limit) become null."""
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _print_table(data: dict, prefix: str = "") -> None:
    for key, value in data.items():
        if isinstance(value, dict):
            _print_table(value, f"{prefix}{key}.")
        else:
            print(f"{prefix}{key:<28}  {_format(value)}")


def _run_hinge(args: argparse.Namespace, problem) -> int:
    """A torque- or servo-driven hinge: one run, its end state and its energy; with --mu also
    the speed law of the skidding racer (terminal speed or growth)."""
    from ..analysis.energy import torque_run_summary

    friction = friction_from_args(args)  # checked before any run
    data = torque_run_summary(problem.params, problem.control, problem.t_end, problem.state)
    if friction is not None:
        from ..analysis.skidding import speed_law

        initial = problem.initial
        data["skidding"] = speed_law(
            problem.simulation_params, problem.control, friction, periods=args.periods,
            v1_0=initial.get("v1_0", 0.0), phi_0=initial.get("phi_0"),
            dphi_0=initial.get("dphi_0"),
        ).as_dict()  # fmt: skip
    provenance = problem_echo(problem)["provenance"]
    if args.json:
        print(json.dumps(_finite({"preset": problem.name, "provenance": provenance, **data}),
                         allow_nan=False))  # fmt: skip
        return 0
    print(f"preset: {problem.name} ({problem.figure}); problem: {provenance}")
    _print_table(data)
    return 0


def run(args: argparse.Namespace) -> int:
    """Resolve the problem, analyse it, print JSON or a table."""
    problem = resolve_problem(args)
    from ..analysis.summary import analyze
    from ..hinge_control import is_torque_control

    budgets = budget_options(args)
    if is_torque_control(problem.control):
        if budgets:
            raise InvalidParameterError(
                f"--{'/--'.join(b.replace('_', '-') for b in budgets)} bound the period map "
                "of a prescribed hinge angle; a torque-driven hinge is one ODE run without them"
            )
        return _run_hinge(args, problem)
    # with --mu (or a config's [floor]) the hinge's energy is taken at the terminal speed on
    # that floor, from the same stick/slip run as the speed law
    problem = with_floor(problem, args)
    result = analyze(problem.scenario, **budgets, floor_periods=args.periods)
    data = result.to_dict()
    skidding = None if problem.scenario.floor is None else data["energy"].pop("speed_law")
    provenance = problem_echo(problem)["provenance"]
    units = result.units()
    if args.json:
        extra = {} if skidding is None else {"skidding": skidding}
        print(json.dumps({"preset": problem.name, "provenance": provenance, **data, **extra,
                          "units": units}, allow_nan=False))  # fmt: skip
        return 0
    notes = result.notes()
    print(f"preset: {problem.name} ({problem.figure}); problem: {provenance}; "
          f"units: {result.unit_system}")
    skip = {"params", "control", "initial", "motion_basis", "energy", "unit_system"}
    width = max(len(k) for k in data)
    for key, value in data.items():
        if key in skip:
            continue
        if value is None:
            if key in ("circle_radius", "circle_centre") and data["regime"] == "viscous":
                print(f"{key:<{width}}  none (straight drift)")
            continue
        text = _format(value)
        if key == "turn_times" and result.motion != "turning":
            text = "none"
        if key == "motion":
            text = f"{value}: {result.motion_basis}"
        note = notes.get(key)
        unit = units.get(key, "1")
        text += "" if unit == "1" or not isinstance(value, int | float | list) else f" {unit}"
        print(f"{key:<{width}}  {text}" + (f"   [{note}]" if note else ""))
    for key in ("params", "control", "initial"):
        items = " ".join(f"{k}={v if isinstance(v, (str, list)) else format_number(v)}"
                         for k, v in data[key].items())  # fmt: skip
        print(f"{key:<{width}}  {items}")
    if data.get("energy"):
        from ..analysis.energy import energy_units

        energy = dict(data["energy"])
        print(f"operating point: {energy.pop('operating_point')}")
        energy_unit = energy_units(result.unit_system)
        print(f"energy units: torque {energy_unit['torque']}, power {energy_unit['power']}, "
              f"work {energy_unit['work']}, speed {energy_unit['speed']}")
        _print_table(energy, "energy.")
    if skidding is not None:
        print(f"skidding (mu = {format_number(skidding['mu'])}, {skidding['periods']} periods):")
        for key, value in skidding.items():
            if value is not None and key not in ("mu", "alpha", "periods"):
                print(f"  {key:<{width - 2}}  {_format(value)}")
    return 0
