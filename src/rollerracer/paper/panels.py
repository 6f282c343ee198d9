"""What each panel of the paper shows and the simulation behind it.

:data:`PANELS` lists every panel of Figs 3-10 (its preset, time span, sampling and the number
of turns it shows); :func:`simulate_panel` runs it and returns a :class:`PanelRun` (the
problem, the trajectory, the turning times). :func:`find_turns` and :func:`fragment_spans`
measure the turning times and the spans of Fig. 5's fragments. Drawing a run is
:func:`rollerracer.plotting.figures.paper_panel`'s job; this module never draws.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InvalidParameterError
from ..model.turns import turns_of_run
from ..presets import preset
from ..simulation import simulate

if TYPE_CHECKING:
    from ..presets import Preset
    from ..trajectory import Trajectory

__all__ = [
    "PanelSpec",
    "PANELS",
    "PanelRun",
    "panel_names",
    "panel_spec",
    "find_turns",
    "fragment_spans",
    "simulate_panel",
]


@dataclass(frozen=True)
class PanelSpec:
    """How one panel of the paper is run.

    Attributes
    ----------
    name
        panel name (``fig3a`` ...), also the output file name.
    preset
        the preset with its parameters.
    kind
        ``"v1"``, ``"multipliers"``, ``"omega"``, ``"trajectory"`` or ``"fragments"``
        (Fig. 5: fragment A, the start, and fragment B, around the turn).
    t_end
        end of the time span; None for the preset's.
    per_period
        output samples per period of the control.
    turns
        the number of turns the panel shows (Fig. 5: 1, Fig. 6: 2); the time span is
        then chosen by the turning analysis: it ends half a leg after the last turn shown.
    equal
        equal axis scales (trajectory panels).
    what
        one line on what the panel shows.
    extra
        panel-specific numbers (Fig. 5: the frame of fragment A, the width of B).
    engine
        the simulation engine (``"periodic"`` for the long frictionless runs).
    """

    name: str
    preset: str
    kind: str
    t_end: float | None = None
    per_period: int = 100
    turns: int = 0
    equal: bool = True
    what: str = ""
    extra: Mapping[str, float] = field(default_factory=dict)
    engine: str = "ode"

    @property
    def is_path(self) -> bool:
        """Whether the panel draws the path of P (its time span is not printed)."""
        return self.kind in ("trajectory", "fragments")


#: Every panel of Figs 3-10, in the paper's order.
PANELS: dict[str, PanelSpec] = {
    s.name: s
    for s in (
        PanelSpec("fig3a", "fig3", "v1", 50.0, 100, what="v1(t) without friction"),
        PanelSpec("fig3b", "fig3", "multipliers", 50.0, 100, what="λ1(t), λ2(t) without friction"),
        PanelSpec("fig4a", "fig4a", "omega", 50.0, 100, what="ω(t), β = 0"),
        PanelSpec("fig4b", "fig4b", "omega", 140.0, 100, what="ω(t), β = 3π/2"),
        PanelSpec("fig5", "fig5", "fragments", None, 160, turns=1,
                  what="path of P, fragments A and B",
                  extra={"fragment_a_x": 250.0, "fragment_b_periods": 12.0}, engine="periodic"),
        PanelSpec("fig6", "fig6", "trajectory", None, 160, turns=2, equal=False, engine="periodic",
                  what="path of P over two turns"),
        PanelSpec("fig7", "fig7", "trajectory", 50.0, 100, what="path of P, α = 3/2"),
        PanelSpec("fig8", "fig8", "trajectory", None, 100, what="path of P, ⟨G1⟩ ≠ 0"),
        PanelSpec("fig9a", "fig9", "v1", 100.0, 100, what="v1(t) with viscous friction"),
        PanelSpec("fig9b", "fig9", "multipliers", 100.0, 100,
                  what="λ1(t), λ2(t) with viscous friction"),
        PanelSpec("fig10a", "fig10a", "trajectory", None, 60, equal=False,
                  what="path of P, friction, α = 1/3, β = 0"),
        PanelSpec("fig10b", "fig10b", "trajectory", None, 60, equal=False,
                  what="path of P, friction, α = 3/2, β = 0"),
        PanelSpec("fig10c", "fig10c", "trajectory", None, 100,
                  what="path of P, friction, α = 3/2, β = π/2"),
    )
}  # fmt: skip

#: largest heading change between two samples of a drawn path (radians)
#: tolerances of every run of the reproduction (the report quotes them)
RTOL, ATOL = 1e-10, 1e-12
MAX_TURN_PER_SAMPLE = 0.12
#: upper bound of the samples of one panel
MAX_SAMPLES = 400_000


def panel_names() -> tuple[str, ...]:
    """Names of the paper's panels, in order."""
    return tuple(PANELS)


def panel_spec(name: str) -> PanelSpec:
    """The :class:`PanelSpec` of panel ``name``.

    Raises:
        InvalidParameterError: an unknown panel (the message lists the available ones).
    """
    try:
        return PANELS[name]
    except KeyError:
        raise InvalidParameterError(
            f"unknown panel {name!r}; available: {', '.join(PANELS)}"
        ) from None


def find_turns(traj: Trajectory, period: float | None = None) -> np.ndarray:
    """Turning times of the hinge P along a trajectory, by the definition of
    :mod:`rollerracer.model.turns` (the one ``simulate`` records as ``turn`` events).

    Returns:
        The turning times, increasing (empty when it never turns, or when the run is shorter
        than three periods).
    """
    T = float(traj.control.period if period is None else period)
    return turns_of_run(traj.t, traj.x, traj.y, T, t_start=0.0)[0]


@dataclass(frozen=True, eq=False)
class PanelRun:
    """The simulation behind a panel: the problem, its trajectory and its turning times."""

    spec: PanelSpec
    problem: Preset
    traj: Trajectory
    turns: np.ndarray

    @property
    def t_end(self) -> float:
        return float(self.traj.t[-1])

    @property
    def fragments(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """The time spans of Fig. 5's fragments A and B (:func:`fragment_spans`)."""
        return fragment_spans(self)


def _fragment_a_end(traj: Trajectory, x_max: float) -> float:
    beyond = np.nonzero(np.abs(traj.x) > x_max)[0]
    return float(traj.t[beyond[0]]) if beyond.size else float(traj.t[-1])


def fragment_spans(run: PanelRun) -> tuple[tuple[float, float], tuple[float, float]]:
    """Time spans of Fig. 5's fragments: A from the start until ``|x|`` first exceeds
    ``fragment_a_x``; B ``fragment_b_periods`` periods either side of the first turn."""
    extra = run.spec.extra
    a = (0.0, _fragment_a_end(run.traj, extra.get("fragment_a_x", 250.0)))
    T = run.problem.control.period
    half = extra.get("fragment_b_periods", 12.0) * T
    centre = float(run.turns[0]) if run.turns.size else run.t_end / 2
    b = (max(0.0, centre - half), min(run.t_end, centre + half))
    return a, b


def _tolerances(engine: str, rtol: float, atol: float) -> dict[str, float]:
    """The tolerance options of ``engine``: atol is an option of the ODE engine only."""
    return {"rtol": rtol, "atol": atol} if engine == "ode" else {"rtol": rtol}


def _span_after_turns(problem: Preset, count: int, rtol: float, atol: float, engine: str) -> float:
    """End of a span that shows ``count`` turns: half a leg past the last of them."""
    T = problem.control.period
    starts = np.arange(0.0, problem.t_end + 1e-9, T)
    coarse = simulate(problem.params, problem.control, float(starts[-1]), **problem.initial,
                      t_eval=starts, engine=engine, **_tolerances(engine, rtol, atol))
    found = find_turns(coarse, T)
    if len(found) < count:
        return problem.t_end
    last = found[count - 1]
    previous = found[count - 2] if count >= 2 else 0.0
    return float(min(problem.t_end, last + 0.5 * (last - previous)))


def panel_problem(name: str, overrides: Mapping[str, float] | None = None) -> Preset:
    """The problem of panel ``name``: its preset with the panel's span and ``overrides``."""
    spec = panel_spec(name)
    problem = preset(spec.preset)
    if spec.t_end is not None:
        problem = problem.with_overrides({"t_end": spec.t_end})
    if overrides:
        problem = problem.with_overrides(dict(overrides))
    return problem


def simulate_panel(
    name: str,
    overrides: Mapping[str, float] | None = None,
    *,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    engine: str | None = None,
    fine: bool = True,
    per_period: int | None = None,
) -> PanelRun:
    """Run the simulation of panel ``name`` (its preset, time span and sampling).

    ``overrides`` are ``--set``-style changes of the preset (e.g. ``{"c1": 1, "c2": 2}``), used
    to test other readings of a printed figure. ``engine`` defaults to the panel's;
    ``fine=False`` skips the refinement of the sampling that resolves every loop of a drawn
    path (enough for the numbers of a check, not for a picture); ``per_period`` replaces the
    panel's samples per period.
    """
    spec = panel_spec(name)
    problem = panel_problem(name, overrides)
    engine = spec.engine if engine is None else engine
    t_end = problem.t_end
    if spec.turns:
        t_end = _span_after_turns(problem, spec.turns, rtol, atol, engine)
    T = problem.control.period
    per_period = spec.per_period if per_period is None else int(per_period)
    samples = max(201, int(math.ceil(t_end / T * per_period)) + 1)
    traj = simulate(problem.params, problem.control, t_end, **problem.initial,
                    samples=samples, engine=engine, **_tolerances(engine, rtol, atol))
    if fine and spec.is_path:
        # resolve the loops: the heading may turn by at most MAX_TURN_PER_SAMPLE per sample
        turn = float(np.max(np.abs(np.diff(traj.psi)))) if len(traj) > 1 else 0.0
        if turn > MAX_TURN_PER_SAMPLE:
            finer = min(MAX_SAMPLES, int(samples * turn / MAX_TURN_PER_SAMPLE) + 1)
            if finer > samples:
                traj = simulate(problem.params, problem.control, t_end, **problem.initial,
                                samples=finer, engine=engine,
                                **_tolerances(engine, rtol, atol))
    turns = find_turns(traj) if spec.is_path else np.empty(0)
    return PanelRun(spec=spec, problem=problem, traj=traj, turns=turns)
