"""Options shared by the commands and the helpers that interpret them."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from ..errors import ConfigError, InvalidParameterError, RollerRacerError
from ..io import load_config, parse_set
from ..presets import Preset, chain_preset_names, preset, preset_names, provenance
from ..scenario import Scenario

__all__ = [
    "add_problem_options",
    "resolve_problem",
    "vehicle_problem",
    "is_chain",
    "with_floor",
    "positive_int",
    "positive_float",
    "format_number",
    "problem_echo",
    "angle_initial",
    "BUDGETS",
    "add_budget_options",
    "budget_options",
    "budget_hint",
    "EXTRAS",
    "MissingExtraError",
    "require_extra",
    "extra_of",
    "missing_extra_message",
]


def add_problem_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--preset``, ``--config``, ``--set`` and ``--t-end``, which define the problem."""
    group = parser.add_argument_group(
        "problem",
        "The problem is a preset, then the values of --config, then the --set items, then "
        "--t-end, each overriding the previous ones.",
    )
    group.add_argument(
        "--preset", metavar="NAME", default="fig3",
        help=f"start from this preset (default: fig3); one of {', '.join(preset_names())}; "
        f"chains: {', '.join(chain_preset_names())}",
    )  # fmt: skip
    group.add_argument(
        "--config", metavar="FILE.toml",
        help="TOML file with [params], [control], [initial] tables and t_end (the layout of "
        "the preset files); the keys it gives replace those of the preset",
    )  # fmt: skip
    group.add_argument(
        "--vehicle", metavar="FILE.toml", type=Path, default=None,
        help="a chain of platforms (issue 19, docs/chains.md): a vehicle file of [[platform]], "
        "[[joint]] (and [[rotor]]) tables, run from rest at the origin for 10 periods of its "
        "slowest control (or --t-end), or a chain scenario file (a chain preset's layout); "
        "replaces --preset, and --set takes v1_0 psi_0 x_0 y_0 t_end",
    )  # fmt: skip
    group.add_argument(
        "--set", metavar="KEY=VALUE", action="append", default=[], dest="set_items",
        help="change one value, e.g. --set alpha=1.5 --set k1=0.1 (repeatable); keys: the "
        "parameters J1 J2 M c1 c2 delta eps k1 k2 b1 b2 (a physical preset such as toy: m1 m2 "
        "a1 a2 c1 c2 I1 I2 b1 b2 h1 h2 kappa1 kappa2, in SI units), the control's own keys "
        "(alpha Omega beta for the harmonic gait; kp kd torque_limit for a servo ...), the "
        "initial state v1_0 psi_0 x_0 y_0 (phi_0 dphi_0 for a torque-driven hinge), the "
        "horizon t0 t_end and the floor mu N1 N2 gravity",
    )  # fmt: skip
    group.add_argument(
        "--t-end", metavar="T", type=float, default=None,
        help="end of the time span (> 0); the run starts at t = 0 (default: the preset's)",
    )  # fmt: skip


def resolve_problem(args: argparse.Namespace) -> Preset:
    """The problem the options describe: preset, then --config, then --set, then --t-end.

    Raises:
        ConfigError: unknown preset, bad config file or unknown --set key.
        InvalidParameterError: an invalid value, e.g. --t-end <= 0 (quoted in the message).
    """
    vehicle = getattr(args, "vehicle", None)
    problem = preset(args.preset) if vehicle is None else vehicle_problem(vehicle)
    if vehicle is not None and getattr(args, "config", None):
        raise ConfigError("give --vehicle (a chain) or --config (a scenario), not both")
    if getattr(args, "config", None):
        problem = problem.with_config(load_config(args.config), Path(args.config).name)
    if getattr(args, "set_items", None):
        problem = problem.with_overrides(parse_set(args.set_items))
    t_end = getattr(args, "t_end", None)
    if t_end is not None:
        if not (math.isfinite(t_end) and t_end > 0):
            raise InvalidParameterError(f"--t-end must be a finite number > 0, got {t_end!r}")
        problem = problem.with_overrides({"t_end": t_end})
    return problem


def vehicle_problem(path: Path) -> Preset:
    """The problem of ``--vehicle FILE``: the chain of the file, from rest, as a preset-like
    value (:meth:`rollerracer.Scenario.of_vehicle`); the file's errors are the chain's."""
    scenario = Scenario.load_vehicle(path)
    return Preset(name=scenario.name, figure="none (vehicle file)",
                  source=f"vehicle file {path.name}", description="a chain of platforms",
                  scenario=scenario)


def is_chain(problem: Preset) -> bool:
    """True when the problem's vehicle is a chain (a --vehicle file or a chain preset)."""
    return problem.scenario.chain is not None


def positive_int(minimum: int = 1):
    """An argparse ``type`` accepting integers >= ``minimum``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, got {value}")
        return value

    return parse


def positive_float(text: str) -> float:
    """An argparse ``type`` accepting finite floats > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return value


def format_number(value: float) -> str:
    """A float in a short readable form (up to 10 significant digits)."""
    return f"{value:.10g}"


def problem_echo(problem: Preset) -> dict:
    """The problem as JSON-ready data: provenance label, unit system, parameters (and the
    physical ones when given), control, initial state, horizon, floor."""
    scenario = problem.scenario
    echo = {
        "provenance": provenance(problem),
        "unit_system": scenario.units,
        "params": problem.params.as_dict(),
        "control": problem.control.as_dict(),
        "initial": dict(problem.initial),
        "t_end": problem.t_end,
    }
    if scenario.physical is not None:
        echo["physical"] = {k: v for k, v in scenario.physical.as_dict().items() if k != "formal"}
    if scenario.t0:
        echo["t0"] = scenario.t0
    if scenario.floor is not None:
        echo["floor"] = scenario.floor.as_dict()
    return echo


def with_floor(problem: Preset, args: argparse.Namespace) -> Preset:
    """The problem on the floor of ``--mu`` (and ``--normal-loads``/``--gravity``) when given;
    otherwise as it is (a config's ``[floor]`` table stays)."""
    friction = friction_from_args(args)
    if friction is None:
        return problem
    return problem.with_scenario(problem.scenario.replace(floor=friction))


def angle_initial(problem: Preset) -> dict[str, float]:
    """The initial keywords of a prescribed-angle computation (v1_0, psi_0, x_0, y_0).

    phi_0 and dphi_0 are dropped: a prescribed angle fixes phi and phi' at t = 0 (as in
    ``simulate``), and the analyses of such a run (analyze, slip) take no hinge state.
    """
    return {k: v for k, v in problem.initial.items() if k not in ("phi_0", "dphi_0")}


#: the gravity used for the normal loads when neither --normal-loads nor --gravity is given
DEFAULT_GRAVITY = 9.81


def add_friction_options(group, *, mu_required: bool = False) -> None:
    """Add ``--mu``, ``--normal-loads N1 N2`` and ``--gravity G``: the Coulomb law of the floor."""
    group.add_argument(
        "--mu", metavar="MU", type=float, required=mu_required, default=None,
        help="Coulomb friction coefficient of the ground "
        + ("(> 0)" if mu_required else "(>= 0); with it the wheel pairs skid (the skidding "
           "engine)"),
    )  # fmt: skip
    group.add_argument(
        "--normal-loads", metavar="N", type=float, nargs="+", default=None,
        help="the two normal loads N1 N2 on wheel pairs 1 and 2 (> 0); default: the static "
        "split of the weight under --gravity (needs a preset with physical parameters)",
    )  # fmt: skip
    group.add_argument(
        "--gravity", metavar="G", type=float, default=None,
        help=f"gravity for the normal loads from the masses (default: {DEFAULT_GRAVITY})",
    )  # fmt: skip


def friction_from_args(args: argparse.Namespace):
    """The :class:`~rollerracer.friction.Coulomb` law of ``--mu`` etc., or None without --mu.

    Raises:
        InvalidParameterError: --normal-loads or --gravity without --mu, or bad values.
    """
    from ..friction import Coulomb

    loads, gravity = getattr(args, "normal_loads", None), getattr(args, "gravity", None)
    if args.mu is None:
        if loads is not None or gravity is not None:
            raise InvalidParameterError("--normal-loads and --gravity need --mu")
        return None
    if loads is not None:
        return Coulomb(args.mu, normal_loads=tuple(loads), gravity=gravity)
    return Coulomb(args.mu, gravity=DEFAULT_GRAVITY if gravity is None else gravity)


#: the work budgets a command can raise: option name -> what it bounds (the library keyword
#: of the same name, ``--max-steps`` for ``max_steps``)
BUDGETS = {
    "max_steps": "the most solver steps of the ode engine",
    "max_periods": "the most periods of the control a run or an analysis follows",
    "max_work": "the most work units of the planar quadratures (periodic engine, analyze)",
}


def _budget(text: str) -> int:
    """An argparse ``type`` for a budget: an integer >= 1, also written as 1e9."""
    try:
        value = float(text) if any(c in text for c in ".eE") else int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if not (math.isfinite(value) and value == int(value) and value >= 1):
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return int(value)


def add_budget_options(group, defaults: dict[str, str]) -> None:
    """Add ``--max-steps`` etc. for the budgets named in ``defaults`` (name -> default text);
    each is None unless given, so the library's default applies."""
    for name, default in defaults.items():
        group.add_argument(
            "--" + name.replace("_", "-"), metavar="N", type=_budget, default=None,
            help=f"{BUDGETS[name]} (default: {default}); raise it when a run is refused",
        )  # fmt: skip


def budget_options(args: argparse.Namespace) -> dict[str, int]:
    """The budgets given on the command line, as library keywords."""
    return {name: getattr(args, name) for name in BUDGETS
            if getattr(args, name, None) is not None}


def budget_hint(option: str, args: argparse.Namespace | None) -> str:
    """Where the command line raises the budget ``option`` ("" if this command cannot)."""
    if args is None or not hasattr(args, option):
        return ""
    return f" (on the command line: --{option.replace('_', '-')} N)"


# --- optional extras ---------------------------------------------------------------------

#: the optional extras of pyproject.toml and the top-level modules each provides
EXTRAS: dict[str, tuple[str, ...]] = {
    "studies": ("dask", "distributed", "zarr"),
    "explorer": ("panel", "bokeh"),
    "video": ("imageio_ffmpeg",),
}


class MissingExtraError(RollerRacerError):
    """A command needs an optional extra that is not installed (the message names it)."""


def missing_extra_message(command: str, extra: str, reason: str = "") -> str:
    """The one-line error of a command run without the ``extra`` it needs."""
    what = f" {reason}" if reason else ""
    return (f"the '{command}' command needs the '{extra}' extra{what}: "
            f"pip install 'rollerracer[{extra}]'")  # fmt: skip


def extra_of(exc: ImportError) -> str | None:
    """The extra whose module failed to import in ``exc`` (None for any other module)."""
    top = (exc.name or "").split(".")[0]
    return next((extra for extra, modules in EXTRAS.items() if top in modules), None)


def require_extra(command: str, extra: str, reason: str = "") -> None:
    """Import the modules of ``extra`` now, before any work, so that a missing one is one line.

    Raises:
        MissingExtraError: a module of the extra cannot be imported (the message names it).
    """
    import importlib

    for module in EXTRAS[extra]:
        try:
            importlib.import_module(module)
        except ImportError as exc:
            message = missing_extra_message(command, extra, reason)
            raise MissingExtraError(f"{message} ({exc})") from None
