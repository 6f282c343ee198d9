"""``rollerracer simulate``: integrate one run and write it or summarise it."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..engines import engine_names
from ..engines.ode import DEFAULT_MAX_STEPS, METHODS
from ..engines.periodic import DEFAULT_MAX_PERIODS, DEFAULT_MAX_WORK
from ..errors import InvalidParameterError, OutputError
from ..io import check_writable
from ..presets import provenance
from .common import (
    add_budget_options,
    add_friction_options,
    add_problem_options,
    budget_options,
    format_number,
    friction_from_args,
    is_chain,
    positive_float,
    positive_int,
    resolve_problem,
    with_floor,
)

HELP = "integrate one run and write the trajectory (CSV or NetCDF) or print a summary"

SUFFIXES = (".csv", ".nc")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``simulate`` command."""
    parser = subparsers.add_parser(
        "simulate",
        help=HELP,
        description="Integrate the reduced equation (2.6) for v1 with the reconstruction "
        "(2.7) of the planar motion from t = 0 to t_end, and write the columns t, phi, dphi, "
        "v1, v2, omega, psi, x, y, lambda1, lambda2 at evenly spaced times.",
        epilog="Example: rollerracer simulate --preset fig3 --t-end 100 --out t.csv; "
        "with skidding: rollerracer simulate --preset toy --mu 0.3 --out skid.csv; a chain "
        "of platforms (docs/chains.md): rollerracer simulate --vehicle chain.toml --out c.csv "
        "or --preset trailer3",
    )
    add_problem_options(parser)
    skid = parser.add_argument_group(
        "skidding",
        "With --mu the wheel pairs stick while their lateral reaction is within mu N and skid "
        "against Coulomb friction otherwise (engine 'skidding'; needs physical parameters, "
        "e.g. --preset toy); extra columns slip1, slip2 (1 while slipping), s1, s2 (lateral "
        "slip velocities), the energies (torque, power, work, dissipated, skid_dissipation) "
        "and path_length. See docs/skidding.md.",
    )
    add_friction_options(skid)
    group = parser.add_argument_group("integration and output")
    group.add_argument(
        "--samples", metavar="N", type=positive_int(2), default=2001,
        help="number of evenly spaced output times from 0 to t_end inclusive (default: 2001)",
    )  # fmt: skip
    group.add_argument(
        "--rtol", metavar="R", type=positive_float, default=None,
        help="relative tolerance of the engine (default: the engine's, 1e-10)",
    )  # fmt: skip
    group.add_argument(
        "--atol", metavar="A", type=positive_float, default=None,
        help="absolute tolerance (ode engine only; default: 1e-12)",
    )  # fmt: skip
    group.add_argument(
        "--method", choices=METHODS, default=None,
        help="SciPy integration method (ode engine only; default: DOP853)",
    )  # fmt: skip
    group.add_argument(
        "--engine", choices=("auto", *engine_names()), default="auto",
        help="'ode': one integration over the whole span; 'periodic': integrate one period "
        "and use the linearity of (2.6) for the others; 'skidding': stick/slip under --mu; "
        "'auto' (default): skidding with --mu, else the periodic engine beyond 50 periods, "
        "else ode, or the engine that takes the options given",
    )  # fmt: skip
    add_budget_options(group, {
        "max_steps": f"{DEFAULT_MAX_STEPS:,}; ode engine only",
        "max_periods": f"{DEFAULT_MAX_PERIODS:,}; periodic engine only",
        "max_work": f"{DEFAULT_MAX_WORK:.0e}; periodic engine only",
    })  # fmt: skip
    group.add_argument(
        "--out", metavar="FILE", type=Path, default=None,
        help="write the trajectory to FILE.csv (header line of column names) or FILE.nc "
        "(NetCDF); without --out print a short summary",
    )  # fmt: skip
    parser.set_defaults(func=run)


def _unit(text: str) -> str:
    return "" if text == "1" else f" {text}"


def _check_out(args: argparse.Namespace) -> None:
    if args.out is not None:
        if args.out.suffix.lower() not in SUFFIXES:
            suffix = args.out.suffix or "(none)"
            raise OutputError(
                f"cannot write {str(args.out)!r}: unknown file type {suffix!r}; use .csv or .nc"
            )
        check_writable(args.out)  # fail before a long integration, not after


def _run_chain(problem, args: argparse.Namespace) -> int:
    """A chain's run (--vehicle or a chain preset): the chain engine, written or summarised."""
    if friction_from_args(args) is not None:
        raise InvalidParameterError("--mu: a chain runs on ideal knife edges (no floor yet)")
    if args.engine not in ("auto", "chain"):
        raise InvalidParameterError(
            f"--engine {args.engine}: a chain runs on its own engine; leave --engine out")
    budgets = budget_options(args)
    wrong = [f"--{k.replace('_', '-')}" for k in budgets if k != "max_steps"]
    if wrong:
        raise InvalidParameterError(f"{', '.join(wrong)}: a chain's run has --max-steps only")
    _check_out(args)
    from ..simulation import simulate

    options = {name: value for name, value in (("rtol", args.rtol), ("atol", args.atol),
                                               ("method", args.method)) if value is not None}
    run = simulate(problem.scenario, samples=args.samples, **options, **budgets)
    if args.out is not None:
        run.save(args.out)
        print(f"wrote {len(run)} rows x {len(run.names) + 1} columns to {args.out}")
        return 0
    fmt = format_number
    chain = problem.scenario.chain
    freedom = chain.freedom
    print(f"preset:  {problem.name} ({problem.figure}); problem: {provenance(problem)}; "
          f"units: {run.units}")
    print(f"chain:   {chain.n_platforms} platforms, joints "
          + ", ".join(j.kind for j in chain.joints)
          + f", {len(chain.rotors)} rotor(s); free velocities: {freedom.free_velocities}"
          + (" (kinematic)" if freedom.kinematic else ""))
    print("initial: " + " ".join(f"{k}={fmt(v)}" for k, v in problem.initial.items()))
    stats = run.stats
    print(f"t_end:   {fmt(problem.t_end)}  samples={len(run)}  engine=chain  "
          f"method={stats['method']}  rtol={stats['rtol']:g}  atol={stats['atol']:g}  "
          f"nfev={stats['nfev']}")
    print("final:   " + "  ".join(f"{name}={fmt(run[name][-1])}" + _unit(run.column_units(name))
                                  for name in ("v1", "psi", "x", "y")))
    residual = float(abs(run.energy_residual).max())
    print(f"energy:  work={fmt(run['work'][-1])} J  dissipated={fmt(run['dissipated'][-1])} J  "
          f"max |energy_residual|={residual:.3g} J")
    return 0


def run(args: argparse.Namespace) -> int:
    """Resolve the problem, check the output path, integrate, write or summarise."""
    problem = resolve_problem(args)
    if is_chain(problem):
        return _run_chain(problem, args)
    problem = with_floor(problem, args)
    if args.out is not None:
        if args.out.suffix.lower() not in SUFFIXES:
            suffix = args.out.suffix or "(none)"
            raise OutputError(
                f"cannot write {str(args.out)!r}: unknown file type {suffix!r}; use .csv or .nc"
            )
        check_writable(args.out)  # fail before a long integration, not after

    from ..simulation import simulate

    traj = simulate(
        problem.scenario,
        samples=args.samples,
        engine=args.engine,
        **{
            name: value
            for name, value in (("rtol", args.rtol), ("atol", args.atol), ("method", args.method))
            if value is not None
        },
        **budget_options(args),
    )
    for stop in (e for e in traj.events if e.kind == "singular_stop"):
        print(f"rollerracer: note: the run stopped at t = {format_number(stop.t)} before "
              f"t_end: the hinge reached phi = {format_number(stop.detail['phi'])}, where "
              f"{stop.detail['why']} (the knife-edge model breaks down there)",
              file=sys.stderr)  # fmt: skip
    if args.out is not None:
        traj.save(args.out)  # labelled by simulate: provenance and unit system
        print(f"wrote {len(traj.t)} rows x {len(traj.columns)} columns to {args.out}")
        return 0

    fmt = format_number
    print(f"preset:  {problem.name} ({problem.figure}); problem: {provenance(problem)}; "
          f"units: {traj.units}")
    print("params:  " + " ".join(f"{k}={fmt(v)}" for k, v in problem.params.as_dict().items()))
    control = problem.control.as_dict()
    print(
        f"control: {control.pop('kind')} "
        + " ".join(f"{k}={v if isinstance(v, list | dict) else fmt(v)}"
                   for k, v in control.items())
    )
    print("initial: " + " ".join(f"{k}={fmt(v)}" for k, v in problem.initial.items()))
    print(
        f"t_end:   {fmt(problem.t_end)}  samples={len(traj.t)}  engine={traj.engine}  "
        f"method={traj.method}  rtol={traj.rtol:g}  atol={traj.atol:g}  nfev={traj.nfev}"
    )
    print("final:   " + "  ".join(
        f"{name}={fmt(traj[name][-1])}" + _unit(traj.column_units(name))
        for name in ("v1", "psi", "x", "y")))
    if traj.slip1 is not None:
        info = traj.info
        first = (
            f"first slip at t={fmt(info['first_slip_t'])} on pair {info['first_slip_pair']}"
            if info["first_slip_pair"]
            else "no slip"
        )
        print(
            f"skidding: mu={fmt(info['mu'])}  N1={fmt(info['N1'])}  N2={fmt(info['N2'])}  "
            f"{first}  switches={info['switches']}  samples slipping: "
            f"pair 1 {fmt(traj.slip1.mean())}, pair 2 {fmt(traj.slip2.mean())}"
        )
    return 0
