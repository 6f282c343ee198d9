"""What the explorer computes, without any widget: problem from inputs, run, summary, files.

The page and the notebook object (:mod:`.app`) only collect values and draw; everything they
show comes from here, through the public library API: a problem is a
:class:`~rollerracer.presets.Preset` with a configuration layered on top (so every value is
validated by the library and a bad one raises its one-line :class:`RollerRacerError`), a run is
:func:`rollerracer.simulate`, the summary is :func:`rollerracer.analysis.summary.analyze`, and
the downloads are :func:`rollerracer.io.dumps_config` and :meth:`Trajectory.to_csv`.
"""

from __future__ import annotations

import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..analysis.summary import AnalysisResult, analyze
from ..engines import engine_names
from ..geometry import points
from ..io import INITIAL_KEYS, PARAM_KEYS, dumps_config
from ..presets import Preset, preset
from ..simulation import simulate
from ..trajectory import WHEEL_COLUMNS, Trajectory

__all__ = [
    "ENGINES",
    "DEFAULT_ENGINE",
    "DEFAULT_SAMPLES",
    "BASE_COLUMNS",
    "Inputs",
    "inputs_from_preset",
    "build_problem",
    "run",
    "summarize",
    "summary_rows",
    "ECHO_KEYS",
    "extra_columns",
    "EXTRA_FIGURES",
    "extra_figures",
    "plotted_columns",
    "vehicle_lines",
    "config_text",
    "csv_bytes",
]

#: The registered engines, and "auto" (the library picks the best suited one).
ENGINES: tuple[str, ...] = (*engine_names(), "auto")
#: The periodic engine by default: for t_end <= 200 it answers in tens of milliseconds where the
#: ODE engine needs about 0.25 s (benchmarks/bench_explorer.py), and it is exact up to its
#: quadrature tolerance; "ode" and "auto" stay one click away.
DEFAULT_ENGINE = "periodic"
#: Output times per run: enough to draw any panel, bounded so that the page stays light.
DEFAULT_SAMPLES = 2001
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
        params: ``{J1: ..., ..., b2: ...}``.
        control: a ``[control]`` table: ``kind`` "harmonic" (alpha, Omega, beta) or "fourier"
            (Omega, a0, cos, sin).
        initial: ``{v1_0, psi_0, x_0, y_0}``.
        t_end: end of the time span.
        engine: one of :data:`ENGINES`.
        samples: number of output times.
    """

    preset: str
    params: Mapping[str, Any]
    control: Mapping[str, Any]
    initial: Mapping[str, Any]
    t_end: Any
    engine: str = DEFAULT_ENGINE
    samples: int = DEFAULT_SAMPLES


def inputs_from_preset(name: str, engine: str = DEFAULT_ENGINE,
                       samples: int = DEFAULT_SAMPLES) -> Inputs:
    """The inputs that reproduce the preset ``name`` exactly."""
    p = preset(name)
    return Inputs(
        preset=name,
        params=p.params.as_dict(),
        control=p.control.as_dict(),
        initial=dict(p.initial),
        t_end=p.t_end,
        engine=engine,
        samples=samples,
    )


def build_problem(inputs: Inputs) -> Preset:
    """The validated problem the inputs describe (the preset with the inputs layered on top).

    Raises:
        RollerRacerError: an unknown preset or key, or a value the library refuses (its
            message quotes the value).
    """
    params = {k: inputs.params[k] for k in PARAM_KEYS if k in inputs.params}
    initial = {k: inputs.initial[k] for k in INITIAL_KEYS if k in inputs.initial}
    return preset(inputs.preset).with_config(
        {"params": params, "control": dict(inputs.control), "initial": initial,
         "t_end": inputs.t_end}
    )


def run(problem: Preset, engine: str = DEFAULT_ENGINE,
        samples: int = DEFAULT_SAMPLES) -> Trajectory:
    """Simulate the problem (``rr.simulate`` from the problem's initial state)."""
    return simulate(problem.params, problem.control, problem.t_end, problem.state,
                    engine=engine, samples=samples)


def summarize(problem: Preset) -> AnalysisResult:
    """The ``rollerracer analyze`` summary of the problem."""
    return analyze(problem.params, problem.control, problem.t_end, **problem.initial)


def _format(value: Any) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return ", ".join(_format(v) for v in value) if value else "(none)"
    if isinstance(value, dict):
        return " ".join(f"{k}={_format(v)}" for k, v in value.items())
    return f"{value:.10g}"


#: Keys of the summary that echo the inputs (the page shows those as inputs already).
ECHO_KEYS: tuple[str, ...] = ("params", "control", "initial", "preset", "provenance")


def summary_rows(result: AnalysisResult) -> list[tuple[str, str]]:
    """(key, text) rows of the summary, as ``rollerracer analyze`` prints them.

    Keys of the other regime (None) and the echo of the inputs (:data:`ECHO_KEYS`) are left
    out; numbers have 10 significant digits.
    """
    return [(key, _format(value)) for key, value in result.to_dict().items()
            if value is not None and key not in ECHO_KEYS]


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


def config_text(problem: Preset, engine: str, samples: int) -> str:
    """A TOML configuration that ``rollerracer simulate --config`` reads back to this problem.

    The engine and the number of samples are not part of a configuration; a comment gives
    the command line that repeats the run.
    """
    config = problem.as_config()
    config["description"] = f"Explored from preset {problem.name}. {problem.description}"
    header = (
        "# Written by 'rollerracer explore'. Repeat the run with\n"
        f"#   rollerracer simulate --config FILE.toml --engine {engine} --samples {samples}"
        " --out run.csv\n"
    )
    return header + dumps_config(config)


def csv_bytes(traj: Trajectory) -> bytes:
    """The trajectory as :meth:`Trajectory.to_csv` writes it."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "trajectory.csv"
        traj.to_csv(path)
        return path.read_bytes()
