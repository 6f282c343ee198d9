"""``rollerracer plot``: plot quantities of one run against time, or the path of P."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from ..errors import InvalidParameterError, OutputError
from ..io import check_writable
from .common import (
    add_friction_options,
    add_problem_options,
    friction_from_args,
    is_chain,
    positive_int,
    resolve_problem,
    with_floor,
)

HELP = ("plot v1, omega, lambda1, lambda2, the hinge torque, power or energy (against t) or the "
        "trajectory of P for one run")

#: the quantities of --quantity, in the order of the panels
ALLOWED = ("v1", "v2", "omega", "lambda1", "lambda2", "phi", "psi", "torque", "power",
           "energy", "trajectory", "torque_speed")
SUFFIXES = (".png", ".svg", ".pdf")
#: the panels of a chain's plot: the paths of every platform, the joint angles
CHAIN_ALLOWED = ("trajectory", "phi")
ASPECTS = ("equal", "auto")
#: default output samples per period of the control in the time window (a drawn path then
#: moves less than a pixel between samples at full view of the fig5 run to t = 4000), and
#: the bounds of the default count
SAMPLES_PER_PERIOD = 100
MIN_SAMPLES, MAX_SAMPLES = 4001, 400_001
#: samples per period before the window (the grey context of a trajectory)
CONTEXT_PER_PERIOD = 20
#: colour of the path before the time window
EARLIER_COLOUR = "0.78"


def _quantities(text: str, allowed: tuple[str, ...] = ALLOWED,
                what: str = "") -> tuple[str, ...]:
    items = tuple(dict.fromkeys(q.strip() for q in text.split(",") if q.strip()))
    bad = [q for q in items if q not in allowed]
    if bad or not items:
        raise InvalidParameterError(
            f"unknown quantity {', '.join(map(repr, bad)) or '(none)'}{what}; "
            f"allowed: {', '.join(allowed)}"
        )
    return items


def _limits(text: str) -> tuple[float, float]:
    """argparse type of --xlim/--ylim: 'LOW,HIGH' with LOW < HIGH, both finite."""
    parts = text.split(",")
    try:
        low, high = (float(v) for v in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected LOW,HIGH (two numbers), got {text!r}") from None
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise argparse.ArgumentTypeError(f"expected finite LOW < HIGH, got {text!r}")
    if not math.isfinite(high - low):  # matplotlib's ticks overflow on such an axis
        raise argparse.ArgumentTypeError(f"the span HIGH - LOW must be finite, got {text!r}")
    return low, high


def _window(problem, t_start: float | None, t_stop: float | None) -> tuple[float, float]:
    lo = 0.0 if t_start is None else t_start
    hi = problem.t_end if t_stop is None else t_stop
    for name, value in (("--t-start", lo), ("--t-stop", hi)):
        if not math.isfinite(value) or value < 0:
            raise InvalidParameterError(f"{name} must be a finite number >= 0, got {value!r}")
    if not lo < hi:
        raise InvalidParameterError(f"the time window must have t_start < t_stop, got "
                                    f"[{lo:g}, {hi:g}]")  # fmt: skip
    if hi > problem.t_end:
        raise InvalidParameterError(f"--t-stop {hi:g} is beyond t_end = {problem.t_end:g}; "
                                    "raise --t-end")  # fmt: skip
    return lo, hi


def sample_times(period: float, window: tuple[float, float], samples: int | None,
                 context: bool) -> np.ndarray:
    """Output times: ``samples`` (default SAMPLES_PER_PERIOD per period, within bounds) in the
    window and, with ``context``, CONTEXT_PER_PERIOD per period before it."""
    lo, hi = window
    if samples is None:
        samples = int(np.clip(SAMPLES_PER_PERIOD * (hi - lo) / period, MIN_SAMPLES, MAX_SAMPLES))
    inside = np.linspace(lo, hi, samples)
    if not context or lo <= 0.0:
        return inside
    before = int(np.clip(CONTEXT_PER_PERIOD * lo / period, 2, MAX_SAMPLES))
    return np.concatenate([np.linspace(0.0, lo, before, endpoint=False), inside])


def period_times(period: float, t_stop: float, samples: int | None) -> np.ndarray:
    """Output times for ``torque_speed``: a whole number of points per period from t = 0
    (the period starts are samples), SAMPLES_PER_PERIOD by default (or ``samples`` over the
    run), up to t_stop."""
    periods = t_stop / period
    per = SAMPLES_PER_PERIOD if samples is None else max(8, math.ceil(samples / periods))
    whole = math.floor(periods + 1e-9)
    times = np.linspace(0.0, whole * period, whole * per + 1)
    if t_stop - times[-1] > 1e-9 * period:
        times = np.concatenate([times, np.arange(times[-1] + period / per, t_stop, period / per),
                                [t_stop]])
    if times.size > MAX_SAMPLES:
        raise InvalidParameterError(
            f"torque_speed samples {per} points per period over {periods:g} periods: "
            f"{times.size} samples, more than {MAX_SAMPLES}; lower --t-stop or --samples")
    return times


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``plot`` command."""
    parser = subparsers.add_parser(
        "plot",
        help=HELP,
        description="Simulate one run and plot the chosen quantities, one panel each: v1, "
        "v2, omega, lambda1, lambda2, phi, psi against time t, or 'trajectory' for the path "
        "of the hinge P in the plane (coloured at the turns, as in Figs 5 and 6), or "
        "'torque_speed' for the hinge's peak |torque| and mean power per period against the "
        "mean v1 of the period (SI units for a physical preset such as toy). The plots "
        "are those of the paper's figures, for any parameter set. The legs of the path are "
        "coloured only when the motion is classified as turning (rollerracer analyze), not "
        "for loops. --t-start/--t-stop draw a time window (the path before it stays visible "
        "in grey); the run is sampled at 100 points per period of the window by default.",
        epilog="Example: rollerracer plot --preset fig9 --set k1=0.2 --quantity v1,lambda1 "
        "--out fig9-k02.png",
    )
    add_problem_options(parser)
    floor = parser.add_argument_group(
        "floor", "With --mu the run skids on a Coulomb floor (the skidding engine; needs a "
        "physical preset such as toy or a config with [physical])")
    add_friction_options(floor)
    group = parser.add_argument_group("plot")
    group.add_argument(
        "--quantity", metavar="Q[,Q]", default=None,
        help=f"comma-separated quantities, from: {', '.join(ALLOWED)} (default: v1); for a "
        f"chain (--vehicle, a chain preset) from: {', '.join(CHAIN_ALLOWED)} (default: both)",
    )  # fmt: skip
    group.add_argument(
        "--samples", metavar="N", type=positive_int(2), default=None,
        help=f"evenly spaced output times in the time window (default: {SAMPLES_PER_PERIOD} "
        f"per period, at least {MIN_SAMPLES}, at most {MAX_SAMPLES})",
    )  # fmt: skip
    group.add_argument(
        "--t-start", metavar="T0", type=float, default=None,
        help="start of the time window drawn (default: 0)",
    )  # fmt: skip
    group.add_argument(
        "--t-stop", metavar="T1", type=float, default=None,
        help="end of the time window drawn, <= t_end; the run ends there (default: t_end)",
    )  # fmt: skip
    group.add_argument(
        "--xlim", metavar="LOW,HIGH", type=_limits, default=None,
        help="horizontal axis limits of every panel (x of the trajectory, t of the others)",
    )  # fmt: skip
    group.add_argument(
        "--ylim", metavar="LOW,HIGH", type=_limits, default=None,
        help="vertical axis limits of every panel (write --ylim=-5,5 when LOW is negative)",
    )  # fmt: skip
    group.add_argument(
        "--aspect", choices=ASPECTS, default="equal",
        help="scales of the trajectory panel: 'equal' (as in the paper) or 'auto' (fill the "
        "panel) (default: equal)",
    )  # fmt: skip
    group.add_argument(
        "--no-earlier", dest="earlier", action="store_false",
        help="with --t-start, do not draw the path before the window",
    )  # fmt: skip
    group.add_argument(
        "--out", metavar="FILE", type=Path, default=Path("plot.png"),
        help="output image, .png, .svg or .pdf (default: plot.png)",
    )  # fmt: skip
    parser.set_defaults(func=run)


def _run_chain(problem, args: argparse.Namespace) -> int:
    """A chain's plot: the paths of its platforms and its joint angles (or one of them)."""
    quantities = _quantities(args.quantity or ",".join(CHAIN_ALLOWED), CHAIN_ALLOWED,
                             " for a chain")
    refused = [name for name, given in (("--mu", friction_from_args(args) is not None),
                                        ("--t-start", args.t_start is not None),
                                        ("--xlim", args.xlim is not None),
                                        ("--ylim", args.ylim is not None)) if given]
    if refused:
        raise InvalidParameterError(f"{', '.join(refused)}: not available for a chain's plot")
    check_writable(args.out)
    window = _window(problem, None, args.t_stop)
    from matplotlib.figure import Figure

    from ..io import atomic_path
    from ..plotting import chain as chain_plots
    from ..plotting.figures import STYLE
    from ..presets import provenance
    from ..simulation import simulate

    period = problem.scenario.chain.period
    samples = args.samples or int(np.clip(SAMPLES_PER_PERIOD * window[1] / period
                                          if math.isfinite(period) else MIN_SAMPLES,
                                          MIN_SAMPLES, MAX_SAMPLES))
    run = simulate(problem.scenario.replace(t_end=window[1]), samples=samples)
    heights = {"trajectory": 5.0, "phi": 2.8}
    fig = Figure(figsize=(6.4, sum(heights[q] for q in quantities)), dpi=STYLE["dpi"],
                 layout="constrained")
    axes = fig.subplots(len(quantities), 1, squeeze=False,
                        height_ratios=[heights[q] for q in quantities])[:, 0]
    for ax, name in zip(axes, quantities, strict=True):
        if name == "trajectory":
            chain_plots.plot_platform_paths(run, ax, equal=args.aspect == "equal")
        else:
            chain_plots.plot_joint_angles(run, ax)
    chain = problem.scenario.chain
    fig.suptitle(f"{provenance(problem)}; t in [0, {window[1]:g}]\n{chain.n_platforms} "
                 f"platforms, joints {', '.join(j.kind for j in chain.joints)}, "
                 f"{len(chain.rotors)} rotor(s)", fontsize=STYLE["title_size"])
    with atomic_path(args.out) as tmp:
        fig.savefig(tmp, format=args.out.suffix.lower().lstrip("."))
    print(f"wrote {', '.join(quantities)} of {problem.name} to {args.out}")
    return 0


def run(args: argparse.Namespace) -> int:
    """Check the request, simulate, draw one panel per quantity and save."""
    if args.out.suffix.lower() not in SUFFIXES:
        raise OutputError(
            f"cannot write {str(args.out)!r}: unknown image type {args.out.suffix or '(none)'!r}; "
            f"use {', '.join(SUFFIXES)}"
        )
    problem = resolve_problem(args)
    if is_chain(problem):
        return _run_chain(problem, args)
    quantities = _quantities(args.quantity or "v1")
    check_writable(args.out)
    problem = with_floor(problem, args)
    window = _window(problem, args.t_start, args.t_stop)

    import textwrap

    from matplotlib.figure import Figure

    from ..analysis.summary import motion_of_trajectory
    from ..io import atomic_path
    from ..paper import find_turns
    from ..plotting import figures
    from ..plotting import hinge as hinge_plots
    from ..presets import provenance
    from ..simulation import simulate

    trajectory = "trajectory" in quantities
    times = sample_times(problem.control.period, window, args.samples,
                         trajectory and args.earlier)  # fmt: skip
    if "torque_speed" in quantities:
        times = period_times(problem.control.period, window[1], args.samples)
    scenario = problem.scenario.replace(t_end=window[1])
    traj = simulate(scenario, t_eval=times, engine="auto")  # the floor's skidding if --mu
    n = len(quantities)
    fig = Figure(figsize=(6.4, 3.2 * n if not trajectory else 3.2 * n + 2),
                 dpi=figures.STYLE["dpi"], layout="constrained")  # fmt: skip
    axes = fig.subplots(n, 1, squeeze=False)[:, 0]
    for ax, name in zip(axes, quantities, strict=True):
        if name == "trajectory":
            # colour the legs only when the motion turns (Figs 5, 6); loops are no turns
            motion, _ = motion_of_trajectory(traj)
            turns = find_turns(traj) if motion == "turning" else None
            figures.plot_trajectory(traj, ax, turns, equal=args.aspect == "equal",
                                    t_range=window,
                                    earlier=EARLIER_COLOUR if args.earlier else None)  # fmt: skip
        elif name == "torque_speed":
            from ..analysis.energy import energy_units, per_period_energy

            figures.plot_torque_speed(per_period_energy(traj, t_range=window), ax,
                                      units=energy_units(traj.units))
        elif name in hinge_plots.HINGE_QUANTITIES:
            getattr(hinge_plots, f"plot_{name}")(traj, ax, t_range=window)
        else:
            figures.plot_quantity(traj, name, ax, t_range=window)
        if args.xlim:
            ax.set_xlim(*args.xlim)
        if args.ylim:
            ax.set_ylim(*args.ylim)
    title = (f"{provenance(problem)}; t in [{window[0]:g}, {window[1]:g}]\n"
             + "\n".join(textwrap.wrap(figures.parameter_line(problem), 90)))  # fmt: skip
    fig.suptitle(title, fontsize=figures.STYLE["title_size"])
    suffix = args.out.suffix.lower().lstrip(".")
    with atomic_path(args.out) as tmp:
        fig.savefig(tmp, format=suffix)
    print(f"wrote {', '.join(quantities)} of {problem.name} to {args.out}")
    return 0
