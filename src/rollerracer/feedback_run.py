"""The run of a feedback control: integrate from decision to decision, record each decision.

Between two decisions the gait is known, so any engine integrates that piece; at a decision
the policy reads the state at the end of the piece and picks the next gait. The control of
every piece is the *realised* schedule so far (the gaits chosen, each from the instant it was
chosen, blended in), so the pieces join into the run of one
:class:`~rollerracer.controls.Schedule`, which the trajectory carries as its control: replaying
it without the policy gives the same run (a test checks this).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .controls import (
    Decision,
    Feedback,
    Measurement,
    Schedule,
    Segment,
    TorqueControl,
    TorqueSchedule,
    TorqueSegment,
)
from .errors import BudgetError
from .scenario import Scenario
from .state import State
from .trajectory import Event, Trajectory

__all__ = ["run_feedback", "concatenate", "CUMULATIVE_COLUMNS"]

#: columns that accumulate from the start of a run (a later piece adds the earlier's end)
CUMULATIVE_COLUMNS: frozenset[str] = frozenset({
    "work", "dissipated", "hinge_work", "viscous_dissipation", "skid_dissipation",
    "path_length", "phi11", "phi12", "phi21", "phi22",
})  # fmt: skip


def _schedule(gaits: list[Any], starts: list[float], blends: list[float | None],
              end: float) -> Schedule | TorqueSchedule:
    """The schedule of ``gaits`` started at ``starts`` (the last one running to ``end``): a
    blended :class:`Schedule` of gaits, or a :class:`TorqueSchedule` of torque laws."""
    bounds = [*starts[1:], end]
    if isinstance(gaits[0], TorqueControl):
        return TorqueSchedule(tuple(TorqueSegment(g, b - s)
                                    for g, s, b in zip(gaits, starts, bounds, strict=True)))
    segments = [Segment(g, duration=b - s, blend=bl)
                for g, s, b, bl in zip(gaits, starts, bounds, blends, strict=True)]  # fmt: skip
    return Schedule(tuple(segments))


def _measure(trajectory: Trajectory, gait: Any, decisions: int) -> Measurement:
    row = {name: float(trajectory[name][-1])
           for name in ("t", "v1", "psi", "x", "y", "phi", "dphi", "omega")}  # fmt: skip
    return Measurement(**row, gait=gait, decisions=decisions)


def run_feedback(scenario: Scenario, times: np.ndarray,
                 run_piece: Callable[[Any, State, np.ndarray, float], Trajectory]) -> Trajectory:
    """The run of a scenario whose control is a :class:`~rollerracer.controls.Feedback`;
    ``run_piece(control, state, times, t_start)`` is one engine run (simulate's)."""
    feedback: Feedback = scenario.control
    t, t_end = scenario.t0, scenario.t_end
    gaits, starts, blends = [feedback.initial], [0.0], [None]
    decisions: list[Decision] = []
    state = scenario.state
    pieces: list[Trajectory] = []
    while True:
        gait = gaits[-1]
        t_next = min(t + feedback.interval(gait), t_end)
        # the open segment runs at least one interval, so its blend fits whatever comes next
        end = max(t_next, starts[-1] + feedback.interval(gait))
        control = _schedule(gaits, starts, blends, end)
        inside = times[(times > t) & (times < t_next)]
        piece_times = np.concatenate([[t], inside, [t_next]])
        piece = run_piece(control, state, piece_times, t)
        pieces.append(piece)
        if t_next >= t_end:
            break
        if len(decisions) >= feedback.max_decisions:
            raise BudgetError(
                f"the feedback run needs more than max_decisions = {feedback.max_decisions} "
                f"decisions before t_end = {t_end:g} (the next at t = {t_next:.6g})",
                option="max_decisions",
            )
        measurement = _measure(piece, gait, len(decisions))
        choice = feedback.check_choice(feedback.policy(measurement), t_next)
        decisions.append(Decision(t_next, measurement, choice))
        if choice is not None and choice != gait:
            blend = None if feedback.drives_torque else feedback.blend if feedback.blend \
                is not None else 0.5 * min(feedback.interval(choice), float(choice.period))
            gaits.append(choice)
            starts.append(t_next)
            blends.append(blend)
        hinge = {"phi": measurement.phi, "dphi": measurement.dphi} if feedback.drives_torque \
            else {}  # a torque-driven hinge carries its angle and rate on
        state = State(v1=measurement.v1, psi=measurement.psi, x=measurement.x, y=measurement.y,
                      **hinge)  # fmt: skip
        t = t_next
    realised = _schedule(gaits, starts, blends, max(t_end, starts[-1] + feedback.interval(
        gaits[-1])))
    joined = concatenate(pieces, control=realised)
    keep = np.isin(joined.t, times)
    columns = {name: joined[name][keep] for name in joined.columns}
    info = {**joined.info, "decisions": len(decisions), "policy":
            getattr(feedback.policy, "__name__", repr(feedback.policy)),
            "unit_system": scenario.units, "provenance": scenario.label,
            # the problem as run: the realised schedule in place of the policy (code)
            "scenario": scenario.replace(control=realised).dumps()}  # fmt: skip
    events = [*joined.events,
              *(Event(d.t, "decision", d.as_event_detail()) for d in decisions)]
    return Trajectory(params=joined.params, control=realised, info=info, events=events,
                      stats=dict(joined.stats), **columns)


def concatenate(pieces: list[Trajectory], control: Any) -> Trajectory:
    """One trajectory from consecutive pieces (each starting where the previous ended): the
    shared boundary rows once, cumulative columns carried on across the joins."""
    first = pieces[0]
    names = [n for n in first.columns if all(n in p.columns for p in pieces)]
    columns: dict[str, list[np.ndarray]] = {n: [np.asarray(first[n])] for n in names}
    for piece in pieces[1:]:
        for name in names:
            values = np.asarray(piece[name])[1:]
            if name in CUMULATIVE_COLUMNS:
                values = values - piece[name][0] + columns[name][-1][-1]
            columns[name].append(values)
    joined = {n: np.concatenate(v) for n, v in columns.items()}
    stats = dict(first.stats)
    for key in ("nfev", "steps", "njev"):
        values = [p.stats.get(key) for p in pieces]
        if all(isinstance(v, int | float) for v in values):
            stats[key] = sum(values)
    stats["pieces"] = len(pieces)
    events = [e for p in pieces for e in p.events]
    return Trajectory(params=first.params, control=control, info=dict(first.info),
                      stats=stats, events=events, **joined)  # fmt: skip
