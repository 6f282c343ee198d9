"""One entry point for the motion of the Roller Racer: ``simulate(scenario)``.

``simulate`` takes a :class:`~rollerracer.scenario.Scenario` (the problem as one value; the
older ``simulate(params, control, t_end, state, ...)`` builds one and keeps working), validates
the output times, builds a :class:`~rollerracer.engines.Problem` and hands it to an engine of
:mod:`rollerracer.engines`: ``"ode"`` (solve_ivp), ``"periodic"``
(the period map), or ``"auto"`` (the most suitable registered engine for the problem and the
horizon). Engine options are given either as an engine object (``engine=ODE(rtol=1e-12)``) or
as keywords next to an engine name (``engine="ode", rtol=1e-12``); an option the chosen engine
does not have is an error.

A horizon that starts at t0 > 0 runs the control shifted by t0
(:func:`rollerracer.controls.shift_control`) from t = 0 and adds t0 to the times, so every
engine continues a run. A :class:`~rollerracer.controls.Feedback` control is integrated from
decision to decision (:mod:`rollerracer.feedback_run`). The trajectory carries the scenario's
provenance and unit system, and a frictionless run on a periodic gait its ``turn`` events (the
turning times of :mod:`rollerracer.model.turns`).
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._validate import finite_float, integer_at_least
from .controls import Feedback, PeriodicControl, shift_control
from .engines import Engine, Problem, choose_engine, make_engine
from .engines.chain import ChainRun, simulate_chain
from .engines.sensitivity import check_names
from .errors import ConfigError, IntegrationError, InvalidParameterError
from .feedback_run import run_feedback
from .model import Model
from .model.turns import turns_of_run
from .params import PhysicalParams, ReducedParams
from .scenario import Scenario
from .state import State
from .trajectory import Event, Trajectory

__all__ = ["simulate", "sample_times", "DEFAULT_SAMPLES", "MAX_SAMPLES"]

DEFAULT_SAMPLES = 2001
#: the largest number of output samples accepted, as samples or t_eval (about 8 bytes x 20
#: columns each, and the engines' work arrays: a memory budget)
MAX_SAMPLES = 2_000_000


def sample_times(t_end: float, samples: int | None, t_eval: ArrayLike | None,
                 t0: float = 0.0) -> np.ndarray:
    """The output times: ``t_eval`` if given, else ``samples`` evenly spaced in [t0, t_end]."""
    if t_eval is not None:
        if samples is not None:
            raise InvalidParameterError("give samples or t_eval, not both")
        try:
            times = np.asarray(t_eval, dtype=float)
        except (TypeError, ValueError):
            raise InvalidParameterError(
                f"t_eval must be an array of numbers, got {t_eval!r}") from None
        if times.ndim != 1 or times.size == 0:
            raise InvalidParameterError(f"t_eval must be a non-empty 1-D array, got {t_eval!r}")
        if times.size > MAX_SAMPLES:
            raise InvalidParameterError(
                f"t_eval may have at most {MAX_SAMPLES} times, got {times.size}")
        if not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
            raise InvalidParameterError("t_eval must be finite and strictly increasing")
        if times[0] < t0 or times[-1] > t_end:
            raise InvalidParameterError(
                f"t_eval must lie in [t0, t_end] = [{t0:g}, {t_end:g}], got [{times[0]:g}, "
                f"{times[-1]:g}]"
            )
        return times
    samples = DEFAULT_SAMPLES if samples is None else samples
    samples = integer_at_least("samples", samples, 2)
    if samples > MAX_SAMPLES:
        raise InvalidParameterError(
            f"samples must be at most {MAX_SAMPLES}, got {samples!r}"
        )
    times = np.linspace(t0, t_end, int(samples))
    times[-1] = t_end
    return times


def split_params(
    params: ReducedParams | PhysicalParams,
) -> tuple[ReducedParams, PhysicalParams | None]:
    """(reduced, physical or None) from either kind of parameters."""
    if isinstance(params, PhysicalParams):
        return params.reduced(), params
    if isinstance(params, ReducedParams):
        return params, None
    raise InvalidParameterError(
        f"params must be ReducedParams or PhysicalParams, got {type(params).__name__}"
    )


def _initial_state(state: State | None, keywords: dict[str, Any]) -> State:
    given = {key[:-2]: value for key, value in keywords.items() if value is not None}
    if state is None:
        return State(**given)
    if not isinstance(state, State):
        raise InvalidParameterError(f"state must be a State, got {state!r}")
    return state.replace(**given) if given else state


def simulate(
    scenario: Scenario | ReducedParams | PhysicalParams,
    control: Any = None,
    t_end: float | None = None,
    state: State | None = None,
    *,
    engine: str | Engine = "auto",
    samples: int | None = None,
    t_eval: ArrayLike | None = None,
    friction: Any = None,
    v1_0: float | None = None,
    psi_0: float | None = None,
    x_0: float | None = None,
    y_0: float | None = None,
    phi_0: float | None = None,
    dphi_0: float | None = None,
    sensitivities: Sequence[str] | None = None,
    **engine_options: Any,
) -> Trajectory | ChainRun:
    """Integrate the Roller Racer over the horizon of ``scenario``.

    Parameters
    ----------
    scenario
        The problem (:class:`~rollerracer.scenario.Scenario`): vehicle, control, initial
        state, horizon [t0, t_end], floor, units. Older scripts pass ``params, control,
        t_end[, state]`` instead (reduced or physical parameters, a control, the end time;
        the keywords ``friction`` and ``v1_0, psi_0, x_0, y_0, phi_0, dphi_0`` belong to that
        form only), which builds the scenario.
    engine
        ``"auto"`` (default: the registered engine best suited to the problem and horizon),
        an engine name (``"ode"``, ``"periodic"``, ...) or an engine object such as
        ``ODE(method="Radau", rtol=1e-8)``.
    samples, t_eval
        Output times: ``samples`` evenly spaced in [t0, t_end] (default 2001) or explicit
        increasing times in [t0, t_end].
    **engine_options
        Options of the named engine, e.g. ``rtol=1e-12`` or ``method="Radau"``; an option the
        engine does not have is an :class:`InvalidParameterError` (never ignored).
    sensitivities
        Parameter names (``["k1", "alpha", "v1_0"]``): the run also carries the exact
        derivatives of v1, psi, x, y, omega, v2 with respect to them,
        ``traj.sensitivity("x", "k1")`` (the ``ode`` engine; docs/sensitivity.md).

    Returns
    -------
    Trajectory or ChainRun
        The racer's :class:`~rollerracer.trajectory.Trajectory`; for a scenario whose vehicle
        is a :class:`~rollerracer.chain.Chain`, the
        :class:`~rollerracer.engines.chain.ChainRun` of the ``chain`` engine (options
        ``method``, ``rtol``, ``atol``, ``max_steps``), labelled as a trajectory is.
    """
    legacy = {"v1_0": v1_0, "psi_0": psi_0, "x_0": x_0, "y_0": y_0, "phi_0": phi_0,
              "dphi_0": dphi_0}  # fmt: skip
    if isinstance(scenario, Scenario):
        given = [name for name, value in (("control", control), ("t_end", t_end),
                                          ("state", state), ("friction", friction),
                                          *legacy.items()) if value is not None]  # fmt: skip
        if given:
            raise InvalidParameterError(
                f"simulate(scenario) takes the problem from the scenario; got also "
                f"{', '.join(given)}: change the scenario instead "
                "(scenario.replace(...) or scenario.with_overrides({...}))"
            )
        return run_scenario(scenario, engine=engine, samples=samples, t_eval=t_eval,
                            sensitivities=sensitivities, **engine_options)  # fmt: skip
    problem = scenario_from_arguments(scenario, control, t_end, state, friction, legacy)
    trajectory = run_scenario(problem, engine=engine, samples=samples, t_eval=t_eval,
                              label=False, sensitivities=sensitivities,
                              **engine_options)  # fmt: skip
    return trajectory


def scenario_from_arguments(params: Any, control: Any, t_end: Any, state: State | None,
                            friction: Any, keywords: dict[str, Any]) -> Scenario:
    """The scenario of the older call ``simulate(params, control, t_end, state, ...)``."""
    split_params(params)  # the message of a wrong type
    if control is None or t_end is None:
        raise InvalidParameterError(
            "simulate needs a Scenario, or params, control and t_end"
        )
    t_end = finite_float("t_end", t_end)
    if t_end <= 0:
        raise InvalidParameterError(f"t_end must be > 0, got {t_end!r}")
    initial = _initial_state(state, keywords)
    return Scenario(vehicle=params, control=control, t_end=t_end, state=initial,
                    floor=friction)  # fmt: skip


def run_scenario(scenario: Scenario, *, engine: str | Engine = "auto",
                 samples: int | None = None, t_eval: ArrayLike | None = None,
                 label: bool = True, sensitivities: Sequence[str] | None = None,
                 **engine_options: Any) -> Trajectory | ChainRun:
    """The run of ``scenario`` (what :func:`simulate` does once it has a scenario)."""
    times = sample_times(scenario.t_end, samples, t_eval, scenario.t0)
    if scenario.chain is not None:
        if sensitivities:
            raise InvalidParameterError(
                "sensitivities are computed for the racer's prescribed-angle runs, not for a "
                "chain")
        return _run_chain(scenario, times, engine, engine_options, label)
    if sensitivities:
        engine, engine_options = _with_sensitivities(scenario, engine, engine_options,
                                                     sensitivities)  # fmt: skip
    if isinstance(scenario.control, Feedback):
        return run_feedback(scenario, times, lambda control, state, piece, start: _run_segment(
            scenario, control, state, piece, engine, engine_options, start))
    trajectory = _run_segment(scenario, scenario.control, scenario.state, times, engine,
                              engine_options, scenario.t0)  # fmt: skip
    trajectory = _with_turns(scenario, trajectory)
    info = {**trajectory.info, "unit_system": scenario.units}
    if label:
        info["provenance"] = scenario.label
        with contextlib.suppress(ConfigError):  # a duck-typed control has no TOML table
            info["scenario"] = scenario.dumps()  # the whole problem: the file runs again
    return trajectory.replace(info=info)


def _with_sensitivities(scenario: Scenario, engine: str | Engine, options: dict[str, Any],
                        names: Sequence[str]) -> tuple[str | Engine, dict[str, Any]]:
    """The engine (and options) of a run with sensitivities: the ``ode`` engine only, from
    t0 = 0 (a later start runs a shifted control whose coefficients are not the scenario's),
    not a feedback control (InvalidParameterError saying so otherwise)."""
    names = check_names(names)
    name = engine.name if isinstance(engine, Engine) else engine
    if name not in ("auto", "ode"):
        raise InvalidParameterError(
            f"sensitivities are computed by the 'ode' engine only, got engine {name!r}")
    if scenario.t0 != 0.0 or isinstance(scenario.control, Feedback):
        what = (f"t0 = {scenario.t0!r}" if scenario.t0 != 0.0 else "a feedback control")
        raise InvalidParameterError(
            f"sensitivities need a run from t0 = 0 with a prescribed gait, got {what}")
    if isinstance(engine, Engine):
        return dataclasses.replace(engine, sensitivities=names), options
    return "ode", {**options, "sensitivities": names}
#: the options of a chain's run (:func:`rollerracer.engines.chain.simulate_chain`)
CHAIN_OPTIONS: tuple[str, ...] = ("method", "rtol", "atol", "max_steps")


def _run_chain(scenario: Scenario, times: np.ndarray, engine: str | Engine,
               options: dict[str, Any], label: bool) -> ChainRun:
    """The run of a chain scenario: :func:`~rollerracer.engines.chain.simulate_chain` from
    the scenario's state, labelled with its provenance, units and TOML."""
    if engine not in ("auto", "chain"):
        raise InvalidParameterError(
            f"a chain runs on the 'chain' engine (or 'auto'), got engine={engine!r}")
    unknown = sorted(set(options) - set(CHAIN_OPTIONS))
    if unknown:
        raise InvalidParameterError(
            f"the chain engine has the options {', '.join(CHAIN_OPTIONS)}; got also "
            f"{', '.join(unknown)}")
    s = scenario.state
    run = simulate_chain(scenario.chain, scenario.t_end, v1=s.v1, psi=s.psi, x=s.x, y=s.y,
                         t_eval=times, **options)
    info = {"unit_system": scenario.units}
    if label:
        info.update(provenance=scenario.label, scenario=scenario.dumps())
    return run.with_info(info)


def _run_segment(scenario: Scenario, control: Any, initial: State, times: np.ndarray,
                 engine: str | Engine, engine_options: dict[str, Any],
                 t0: float) -> Trajectory:
    """One engine run of ``control`` from ``initial`` at ``t0``, sampled at ``times`` (in
    absolute time): the engine integrates from 0 with the control shifted by ``t0``."""
    reduced, physical = scenario.params, scenario.physical
    local = shift_control(control, t0)
    problem = Problem(Model(reduced), local, initial, physical=physical, friction=scenario.floor)
    runner = _resolve(engine, engine_options, problem, float(times[-1]) - t0)
    runner.check(problem)
    # every trajectory carries lambda1, lambda2
    problem.model.check_reactions(local if problem.has_angle_control else None)
    try:
        trajectory = runner.run(problem, times - t0 if t0 else times)
    except (OverflowError, ZeroDivisionError, FloatingPointError, MemoryError) as error:
        # a backstop: the checks before a run should leave none of these
        raise IntegrationError(
            f"the {runner.name!r} engine failed with {type(error).__name__}: {error} "
            f"(params {reduced.as_dict()}, control {control!r}, initial {initial!r})"
        ) from None
    _check_finite(trajectory)
    if t0:
        events = [Event(e.t + t0, e.kind, e.detail) for e in trajectory.events]
        # (a run that stopped early, at a singular angle, has fewer samples than asked)
        trajectory = trajectory.replace(t=times[: trajectory.t.size], control=control,
                                        events=events)  # fmt: skip
    return trajectory


def _with_turns(scenario: Scenario, trajectory: Trajectory) -> Trajectory:
    """The run with its ``turn`` events (:mod:`rollerracer.model.turns`) when it is a
    frictionless racer on a periodic gait, rolling (no floor): the motion whose turns the
    paper studies.  With friction the motion settles on a circle or a line and has none."""
    p = scenario.params
    if not (isinstance(scenario.control, PeriodicControl) and scenario.floor is None
            and p.k1 == 0 and p.k2 == 0):
        return trajectory
    period = float(scenario.control.period)
    turns, axis = turns_of_run(trajectory.t, trajectory.x, trajectory.y, period)
    if axis is None:
        return trajectory
    events = [Event(t, "turn", {"axis": axis, "period": period}) for t in turns]
    return trajectory.replace(events=sorted([*trajectory.events, *events], key=lambda e: e.t))


def _check_finite(trajectory: Trajectory) -> None:
    """IntegrationError naming the first non-finite column and time (an overflow)."""
    for name in ("v1", "psi", "x", "y", "omega", "v2", "lambda1", "lambda2"):
        values = np.asarray(trajectory[name])
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise IntegrationError(
                f"the run overflows: {name} is {values[bad[0]]!r} at t = "
                f"{trajectory.t[bad[0]]:.6g} (the motion leaves floating point)"
            )


def _resolve(engine: str | Engine, options: dict[str, Any], problem: Problem, t_end: float):
    if isinstance(engine, Engine):
        if options:
            raise InvalidParameterError(
                f"give the options {sorted(options)} inside the engine object {engine!r}, "
                "not as keywords"
            )
        return engine
    if engine == "auto":
        return choose_engine(problem, t_end, options)
    return make_engine(engine, options)
