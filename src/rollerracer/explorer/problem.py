"""What the explorer computes, without any widget: problem from inputs, run, summary, files.

The page and the notebook object (:mod:`.app`) only collect values and draw; everything they
show comes from here, through the public library API. A problem is a
:class:`~rollerracer.presets.Preset` whose :class:`~rollerracer.scenario.Scenario` has the
page's values layered on top (so every value is validated by the library and a bad one raises
its one-line :class:`RollerRacerError`, and the scenario's provenance says what was changed:
"custom, from fig9 with J1=10"); a run is ``rr.simulate(problem.scenario, ...)``, the summary
is :func:`rollerracer.analysis.summary.analyze` of the scenario, and the downloads are
:meth:`Scenario.dumps` and :meth:`Trajectory.to_csv`.

**Vehicle.** A preset with physical parameters (``toy``) is edited in those (m1, m2, a1, ...,
kappa2), in its unit system (SI); a paper preset in the reduced parameters of (2.6).

**Floor.** ``mu`` empty or 0 is the paper's ideal knife edges; mu > 0 is the Coulomb floor
``Coulomb(mu, gravity=9.81)`` (the normal loads from the static split of the weight), which the
skidding engine integrates. The skidding model needs the masses and offsets of the platforms,
so a reduced preset refuses mu > 0 with a message saying so (normal loads alone would not do:
once a wheel pair slips the motion depends on more than the reduced parameters).
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._validate import finite_float
from ..analysis.summary import RESULT_DIMENSIONS, AnalysisResult, analyze
from ..engines import engine_names
from ..errors import InvalidParameterError
from ..geometry import points
from ..io import INITIAL_KEYS, PARAM_KEYS, PHYSICAL_KEYS
from ..presets import Preset, preset
from ..scenario import Scenario
from ..simulation import simulate
from ..trajectory import WHEEL_COLUMNS, Trajectory
from ..units import QUANTITIES, quantity_unit, unit

__all__ = [
    "ENGINES",
    "DEFAULT_ENGINE",
    "FLOOR_ENGINE",
    "DEFAULT_SAMPLES",
    "GRAVITY",
    "BASE_COLUMNS",
    "PAGE_INITIAL_KEYS",
    "EXTRA_KEYS",
    "Inputs",
    "inputs_from_preset",
    "inputs_from_problem",
    "inputs_from_overrides",
    "vehicle_keys",
    "slider_range",
    "input_label",
    "column_label",
    "engine_for_floor",
    "floor_given",
    "build_problem",
    "run",
    "summarize",
    "summary_rows",
    "SUMMARY_DIMENSIONS",
    "summary_unit",
    "ECHO_KEYS",
    "extra_columns",
    "EXTRA_FIGURES",
    "extra_figures",
    "plotted_columns",
    "vehicle_lines",
    "config_text",
    "csv_bytes",
]

#: The registered engines ("skidding" among them: the one with a Coulomb floor), and "auto"
#: (the library picks the best suited one: the skidding engine when the floor has friction).
ENGINES: tuple[str, ...] = (*engine_names(), "auto")
#: The periodic engine by default: for t_end <= 200 it answers in tens of milliseconds where the
#: ODE engine needs about 0.25 s (benchmarks/bench_explorer.py), and it is exact up to its
#: quadrature tolerance; "ode" and "auto" stay one click away.
DEFAULT_ENGINE = "periodic"
#: The engine of a run on a Coulomb floor (the others refuse a friction law of the ground).
FLOOR_ENGINE = "skidding"
#: Output times per run: enough to draw any panel, bounded so that the page stays light.
DEFAULT_SAMPLES = 2001
#: The gravity of the page's Coulomb floor (m/s^2): the normal loads are the weight's split.
GRAVITY = 9.81
#: The initial-state keys the page has inputs for (phi_0, dphi_0 only matter for a torque).
PAGE_INITIAL_KEYS: tuple[str, ...] = ("v1_0", "psi_0", "x_0", "y_0")
#: The override keys the page has no input for (kept in :attr:`Inputs.extra`).
EXTRA_KEYS: tuple[str, ...] = ("t0", "phi_0", "dphi_0", "N1", "N2", "gravity")
#: Columns every trajectory has; any other column it carries (wheel angles, hinge torque,
#: skidding modes, ...) gets a plot of its own.
BASE_COLUMNS: tuple[str, ...] = (
    "t", "phi", "dphi", "v1", "v2", "omega", "psi", "x", "y", "lambda1", "lambda2",
)  # fmt: skip


@dataclass(frozen=True)
class Inputs:
    """The raw values of the page's inputs (not validated: the library does that).

    Attributes:
        preset: name of the preset the problem starts from (its texts and any key not given).
        params: the vehicle: ``{J1: ..., ..., b2: ...}`` for a paper preset, the physical
            fields ``{m1: ..., ..., kappa2: ...}`` for a physical one (:func:`vehicle_keys`).
        control: a ``[control]`` table: ``kind`` "harmonic" (alpha, Omega, beta) or "fourier"
            (Omega, a0, cos, sin), or any registered kind.
        initial: ``{v1_0, psi_0, x_0, y_0}`` (phi_0, dphi_0 too if given).
        t_end: end of the time span.
        engine: one of :data:`ENGINES`.
        samples: number of output times.
        mu: the Coulomb coefficient of the floor: None, "" or 0 for the ideal knife edges.
        extra: further flat overrides (``Scenario.override_keys()``) the page has no input for
            (t0, N1, N2, gravity, ...), applied last.
    """

    preset: str
    params: Mapping[str, Any]
    control: Mapping[str, Any]
    initial: Mapping[str, Any]
    t_end: Any
    engine: str = DEFAULT_ENGINE
    samples: int = DEFAULT_SAMPLES
    mu: Any = None
    extra: Mapping[str, Any] = field(default_factory=dict)


def vehicle_keys(problem: Preset | Scenario) -> tuple[str, ...]:
    """The vehicle fields the page edits: the physical ones (without the unknown wheel radii)
    for a physical problem, the reduced ones of (2.6) otherwise."""
    scenario = problem.scenario if isinstance(problem, Preset) else problem
    if scenario.physical is None:
        return PARAM_KEYS
    values = scenario.physical.as_dict()
    return tuple(k for k in PHYSICAL_KEYS if values.get(k) is not None)


def inputs_from_problem(name: str, scenario: Scenario, engine: str = DEFAULT_ENGINE,
                        samples: int = DEFAULT_SAMPLES,
                        extra: Mapping[str, Any] | None = None) -> Inputs:
    """The inputs that reproduce ``scenario`` (derived from the preset ``name``) exactly."""
    vehicle = scenario.vehicle.as_dict()
    return Inputs(
        preset=name,
        params={k: vehicle[k] for k in vehicle_keys(scenario)},
        control=scenario.control.as_dict(),
        initial=dict(scenario.initial),
        t_end=scenario.t_end,
        engine=engine,
        samples=samples,
        mu=None if scenario.floor is None else scenario.floor.mu,
        extra=dict(extra or {}),
    )


def inputs_from_preset(name: str, engine: str = DEFAULT_ENGINE,
                       samples: int = DEFAULT_SAMPLES) -> Inputs:
    """The inputs that reproduce the preset ``name`` exactly."""
    return inputs_from_problem(name, preset(name).scenario, engine, samples)


def inputs_from_overrides(name: str, overrides: Mapping[str, Any],
                          engine: str = DEFAULT_ENGINE,
                          samples: int = DEFAULT_SAMPLES) -> Inputs:
    """The inputs of the preset ``name`` with flat ``overrides`` (any key of its
    ``Scenario.override_keys()``) applied and validated; the keys the page has no input for
    (t0, phi_0, dphi_0, N1, N2, gravity) go to :attr:`Inputs.extra`; the engine is one that
    has the floor if there is one (:func:`engine_for_floor`).

    Raises:
        ConfigError: an unknown preset or key (the message lists the allowed keys).
        InvalidParameterError: an unknown engine, or a value the library refuses.
    """
    if engine not in ENGINES:
        raise InvalidParameterError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    scenario = preset(name).scenario.with_overrides(dict(overrides))
    extra = {k: v for k, v in overrides.items() if k in EXTRA_KEYS}
    engine = engine_for_floor(engine, scenario.floor is not None)
    return inputs_from_problem(name, scenario, engine, samples, extra)


def _mu(value: Any) -> float | None:
    """The page's mu: None for an empty field or 0 (the ideal knife edges), else a number."""
    if value is None or (isinstance(value, str) and not value.strip()):
        return None
    mu = finite_float("mu", value)
    return None if mu == 0 else mu


def floor_given(mu: Any) -> bool:
    """Whether the page's mu asks for a Coulomb floor (a number > 0; InvalidParameterError
    for a value that is not a number)."""
    return _mu(mu) is not None


def build_problem(inputs: Inputs) -> Preset:
    """The validated problem the inputs describe (the preset with the inputs layered on top).

    The vehicle and the floor go in as flat overrides (so the provenance lists each changed
    value), the control, the initial state and t_end as a configuration layered on top.

    Raises:
        RollerRacerError: an unknown preset or key, a value the library refuses (its message
            quotes the value), or mu > 0 on a preset without physical parameters.
    """
    base = preset(inputs.preset)
    keys = vehicle_keys(base)
    initial = {k: inputs.initial[k] for k in INITIAL_KEYS if k in inputs.initial}
    problem = base.with_config(
        {"control": dict(inputs.control), "initial": initial, "t_end": inputs.t_end})
    flat: dict[str, Any] = {k: inputs.params[k] for k in keys if k in inputs.params}
    mu = _mu(inputs.mu)
    if mu is not None and base.physical is None:
        raise InvalidParameterError(
            f"mu = {mu!r}: a Coulomb floor needs a physical racer (masses, offsets and moments "
            f"of the platforms, e.g. the 'toy' preset); preset {base.name} has the paper's "
            "reduced parameters only, for which a skidding motion is not defined. Leave mu "
            "empty (or 0) for the ideal knife edges"
        )
    if mu is not None:
        flat["mu"] = mu
        if base.floor is None:
            flat.setdefault("gravity", GRAVITY)
    elif problem.floor is not None:
        problem = problem.with_scenario(problem.scenario.replace(floor=None))
    flat.update(inputs.extra)
    return problem.with_overrides(flat)


def engine_for_floor(engine: str, floor: bool) -> str:
    """The engine the page switches to when the floor changes: the skidding engine for a
    Coulomb floor (unless "auto", which picks it), the default engine again without one."""
    if floor and engine not in (FLOOR_ENGINE, "auto"):
        return FLOOR_ENGINE
    if not floor and engine == FLOOR_ENGINE:
        return DEFAULT_ENGINE
    return engine


def run(problem: Preset | Scenario, engine: str = DEFAULT_ENGINE,
        samples: int = DEFAULT_SAMPLES) -> Trajectory:
    """``rr.simulate(scenario)``: the run carries the scenario's provenance and unit system."""
    scenario = problem.scenario if isinstance(problem, Preset) else problem
    return simulate(scenario, engine=engine, samples=samples)


def summarize(problem: Preset | Scenario) -> AnalysisResult:
    """The ``rollerracer analyze`` summary of the scenario (the ideal knife edges' theory)."""
    scenario = problem.scenario if isinstance(problem, Preset) else problem
    initial = {k: v for k, v in scenario.initial.items() if k in PAGE_INITIAL_KEYS}
    return analyze(scenario.params, scenario.control, scenario.t_end, **initial)


# ------------------------------------------------------------------ ranges, units, labels
#: the sign a physical field may take (for the ranges of its slider; the library validates)
_POSITIVE = ("m1", "m2", "I1", "I2", "h1", "h2")
_NON_NEGATIVE = ("b1", "b2", "kappa1", "kappa2")
#: how far a physical slider reaches around the preset's value (a factor each way)
RANGE_FACTOR = 4.0


def _nice_step(span: float) -> float:
    """A 1-2-5 step giving about 200 steps over ``span``."""
    raw = span / 200
    power = 10 ** math.floor(math.log10(raw))
    return next(m * power for m in (1, 2, 5, 10) if m * power >= raw)


def slider_range(name: str, value: float) -> tuple[float, float, float]:
    """(start, end, step) of the slider of the physical field ``name`` around ``value``: a
    factor :data:`RANGE_FACTOR` each way (from 0 for a field that may be 0, symmetric about 0
    for one of any sign); a zero value gets the range [0, 1] (or [-1, 1])."""
    size = abs(value) if value else 1.0 / RANGE_FACTOR
    if name in _POSITIVE:
        start, end = size / RANGE_FACTOR, size * RANGE_FACTOR
    elif name in _NON_NEGATIVE:
        start, end = 0.0, size * RANGE_FACTOR
    else:
        start, end = -size * RANGE_FACTOR, size * RANGE_FACTOR
    return start, end, _nice_step(end - start)


def _with_unit(name: str, text: str, system: str) -> str:
    """``"name [unit]"`` in SI; the name alone for a pure number and in the paper's
    dimensionless system (the page's title says "dimensionless; angles in radians")."""
    return name if text == "1" or system != "SI" else f"{name} [{text}]"


def input_label(name: str, system: str) -> str:
    """The label of an input: ``"m1 [kg]"``, ``"I1 [kg m^2]"`` in SI
    (:func:`rollerracer.units.quantity_unit`), ``"J1"`` for the paper's presets."""
    return _with_unit(name, quantity_unit(name, system), system)


def column_label(traj: Trajectory, column: str, name: str | None = None) -> str:
    """An axis label of ``column`` in the run's units: ``"v1 [m/s]"`` (SI), ``"v1"`` (the
    paper's); ``name`` replaces the column's name (``""``: the unit alone, ``"[J]"``)."""
    text = _with_unit(column if name is None else name, traj.column_units(column), traj.units)
    return text.strip()


#: the dimension of each summary entry: the analysis's own table
SUMMARY_DIMENSIONS: dict[str, str] = RESULT_DIMENSIONS


def summary_unit(key: str, system: str) -> str:
    """The unit of the summary's ``key`` in SI ("" for a text, a pure number and every
    number of the paper's dimensionless system)."""
    dimension = SUMMARY_DIMENSIONS.get(key, QUANTITIES.get(key))
    text = unit(dimension, system) if dimension is not None else "1"
    return "" if text == "1" or system != "SI" else text


def _format(value: Any, key: str = "", system: str = "dimensionless") -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return ", ".join(_format(v) for v in value) if value else "(none)"
    if isinstance(value, dict):  # a group of numbers (energy): each with its unit
        items = []
        for k, v in value.items():
            text = summary_unit(f"{key}.{k}", system) if not isinstance(v, str) else ""
            items.append(f"{k}={_format(v)}" + (f" {text}" if text else ""))
        return " ".join(items)
    return f"{value:.10g}"


#: Keys of the summary that echo the inputs (the page shows those as inputs already).
ECHO_KEYS: tuple[str, ...] = ("params", "control", "initial", "preset", "provenance")


def summary_rows(result: AnalysisResult, system: str = "dimensionless",
                 floor: Any = None) -> list[tuple[str, str]]:
    """(key, text) rows of the summary, as ``rollerracer analyze`` prints them.

    Keys of the other regime (None) and the echo of the inputs (:data:`ECHO_KEYS`) are left
    out; numbers have 10 significant digits (the units of a row: :func:`summary_unit`; a
    group of numbers such as ``energy`` has them in its text). With a Coulomb ``floor`` a
    last row "floor" says that the summary is the theory of the ideal knife edges.
    """
    rows = [(key, _format(value, key, system)) for key, value in result.to_dict().items()
            if value is not None and key not in ECHO_KEYS]
    if floor is not None:
        law = " ".join(f"{k}={_format(v)}" for k, v in floor.as_dict().items() if v is not None)
        rows.append(("floor", f"Coulomb {law}: the run skids; this summary is the theory of "
                              "the ideal knife edges (no skidding)"))
    return rows


def extra_columns(traj: Trajectory) -> tuple[str, ...]:
    """The columns of ``traj`` beyond :data:`BASE_COLUMNS` (wheel angles, torque, modes ...)."""
    return tuple(c for c in traj.columns if c not in BASE_COLUMNS)


#: How the optional columns are drawn: (tab, figure title, columns of the figure). The page
#: shows one tab at a time, and the browser draws only the figures of the tab shown.
EXTRA_FIGURES: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("hinge", "tau(t): hinge torque", ("torque",)),
    ("hinge", "P(t) = tau dphi/dt: power of the hinge torque", ("power",)),
    ("hinge", "energy since t = 0: work W of the hinge, dissipated D; kinetic energy T",
     ("work", "dissipated", "kinetic_energy")),
    ("wheels", "wheel rotation angles", WHEEL_COLUMNS),
)


def extra_figures(traj: Trajectory) -> tuple[tuple[str, str, tuple[str, ...]], ...]:
    """The figures of the columns of ``traj`` beyond :data:`BASE_COLUMNS`, as (tab, title,
    columns): those of :data:`EXTRA_FIGURES` that the run has, then one figure in the tab
    "more" for each other column (skidding modes, ...)."""
    present = extra_columns(traj)
    figures = []
    for tab, title, columns in EXTRA_FIGURES:
        shown = tuple(c for c in columns if c in present)
        if shown:
            figures.append((tab, title, shown))
    known = {c for _, _, columns in EXTRA_FIGURES for c in columns}
    figures += [("more", f"{c}(t)", (c,)) for c in present if c not in known]
    return tuple(figures)


def plotted_columns(traj: Trajectory, tab: str | None = None) -> dict[str, np.ndarray]:
    """The columns of ``traj`` by name that the page plots in the tab ``tab``: the base
    columns for "motion" (the path and the motion tab), t and the columns of the tab's
    figures (:func:`extra_figures`) for another tab, every column if ``tab`` is None.
    Deferred columns (the energy columns, a second integration) are computed only when
    asked for."""
    if tab is None:
        wanted = set(traj.columns)
    elif tab == "motion":
        wanted = set(BASE_COLUMNS)
    else:
        wanted = {"t"}.union(
            *(columns for shown, _, columns in extra_figures(traj) if shown == tab))
    return {c: np.asarray(traj[c]) for c in traj.columns if c in wanted}


def vehicle_lines(traj: Trajectory, index: int) -> dict[str, list[list[float]]]:
    """The vehicle at sample ``index`` as line segments ``{"xs": [...], "ys": [...]}``.

    Segments: P-C1 and P-C2 (the two platforms) and the two wheel axles R11-R12, R21-R22 from
    :func:`rollerracer.geometry.points`. A zero half-track (the paper's b1 = b2 = 0) is drawn
    as a quarter of the platform length so that the axles stay visible.
    """
    p = traj.params
    b1 = p.b1 if p.b1 > 0 else 0.25 * abs(p.c1)
    b2 = p.b2 if p.b2 > 0 else 0.25 * abs(p.c2)
    i = int(np.clip(index, 0, len(traj) - 1))
    pts = points(traj.x[i], traj.y[i], traj.psi[i], traj.phi[i], p.c1, p.c2, b1, b2)
    segments = [(pts.P, pts.C1), (pts.P, pts.C2), (pts.R11, pts.R12), (pts.R21, pts.R22)]
    return {
        "xs": [[float(a[0, 0]), float(b[0, 0])] for a, b in segments],
        "ys": [[float(a[0, 1]), float(b[0, 1])] for a, b in segments],
    }


def config_text(problem: Preset | Scenario, engine: str, samples: int) -> str:
    """The scenario's exact TOML (:meth:`Scenario.dumps`: the vehicle table, [physical] or
    [params], the control, the initial state, the horizon and the [floor]) that
    ``rollerracer simulate --config`` reads back to this problem.

    The engine and the number of samples are not part of a scenario; comments give the
    provenance of the problem and the command line that repeats the run.
    """
    scenario = problem.scenario if isinstance(problem, Preset) else problem
    header = (
        f"# Written by 'rollerracer explore': {scenario.label}.\n"
        "# Repeat the run with\n"
        f"#   rollerracer simulate --config FILE.toml --engine {engine} --samples {samples}"
        " --out run.csv\n"
    )
    return header + scenario.dumps()


def csv_bytes(traj: Trajectory) -> bytes:
    """The trajectory as :meth:`Trajectory.to_csv` writes it."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "trajectory.csv"
        traj.to_csv(path)
        return path.read_bytes()
