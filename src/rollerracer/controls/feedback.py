"""Feedback: a control that reads the state at chosen instants and picks what comes next.

A :class:`Feedback` control holds a *policy*, a Python callable given a :class:`Measurement`
(the time and the measured state) at each decision instant, that returns the next gait (an
angle control: a new segment, blended in as a schedule's segments are) or ``None`` to keep the
current one. Decisions are taken once per period of the current gait, or every ``every`` time
units. ``simulate`` integrates piecewise from decision to decision with any engine that takes
the gait, and the trajectory it returns records each decision as an event and carries the
*realised* control, a :class:`~rollerracer.controls.schedule.Schedule` that replays the run
exactly without the policy.

A policy is code, not data: a feedback control has no TOML table (its realised schedule has).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .._validate import integer_at_least, positive
from ..errors import InvalidParameterError
from .base import AngleControl, ControlBase, TorqueControl

__all__ = ["Measurement", "Decision", "Feedback", "MAX_DECISIONS"]

#: the most decisions one run may take (a work budget, raised with ``max_decisions``)
MAX_DECISIONS = 100_000


@dataclass(frozen=True)
class Measurement:
    """The state a policy sees at a decision instant (the run's units).

    Attributes:
        t: the time of the decision.
        v1, psi, x, y: speed along platform 1, heading, position of the point the run tracks.
        phi, dphi: hinge angle and rate.
        omega: angular velocity of platform 1.
        gait: the gait running now.
        decisions: how many decisions were taken before this one.
    """

    t: float
    v1: float
    psi: float
    x: float
    y: float
    phi: float
    dphi: float
    omega: float
    gait: Any
    decisions: int


@dataclass(frozen=True)
class Decision:
    """A decision taken: when, what the policy saw, and the gait it chose (None: kept)."""

    t: float
    measurement: Measurement
    gait: Any

    def as_event_detail(self) -> dict[str, Any]:
        """JSON-ready detail for the trajectory's event."""
        m = self.measurement
        return {"v1": m.v1, "psi": m.psi, "x": m.x, "y": m.y, "phi": m.phi,
                "kept": self.gait is None,
                "gait": None if self.gait is None else self.gait.as_dict()}  # fmt: skip


@dataclass(frozen=True, eq=False)
class Feedback(ControlBase):
    """A gait chosen by ``policy`` at each decision instant (module docstring).

    Attributes
    ----------
    policy
        ``policy(measurement) -> AngleControl | None`` (or ``TorqueControl | None``
        when ``initial`` is a torque law: then the hinge's torque is what it decides).
    initial
        the gait (or torque law) run until the first decision.
    every
        the time between decisions (> 0); None: one period of the current gait.
    blend
        the blend time when the gait changes (see Schedule; None: its default).
    max_decisions
        the most decisions the run may take (a work budget).
    """

    kind = "feedback"

    policy: Callable[[Measurement], Any]
    initial: AngleControl
    every: float | None = None
    blend: float | None = None
    max_decisions: int = MAX_DECISIONS

    def __post_init__(self) -> None:
        if not callable(self.policy):
            raise InvalidParameterError(f"policy must be callable, got {self.policy!r}")
        if not isinstance(self.initial, AngleControl | TorqueControl):
            raise InvalidParameterError(
                f"a feedback control's initial gait must be an angle or torque control, got "
                f"{self.initial!r}"
            )
        if self.every is not None:
            object.__setattr__(self, "every", positive("every", self.every))
        if self.blend is not None:
            object.__setattr__(self, "blend", positive("blend", self.blend))
        object.__setattr__(self, "max_decisions",
                           integer_at_least("max_decisions", self.max_decisions, 1))

    @property
    def period(self) -> float:
        """The initial gait's period."""
        return self.initial.period

    def interval(self, gait: Any) -> float:
        """The time until the next decision while ``gait`` runs."""
        return float(self.every) if self.every is not None else float(gait.period)

    @property
    def drives_torque(self) -> bool:
        """True when the policy picks hinge torques (the initial law is a torque control)."""
        return isinstance(self.initial, TorqueControl)

    def check_choice(self, choice: Any, t: float) -> Any:
        """The policy's choice if it is of the initial law's kind or None; else
        InvalidParameterError."""
        kind = TorqueControl if self.drives_torque else AngleControl
        if choice is None or isinstance(choice, kind):
            return choice
        what = "a torque control" if self.drives_torque else "an angle control"
        raise InvalidParameterError(
            f"the policy must return {what} or None, got {choice!r} at t = {t:.6g}"
        )

    def as_dict(self) -> dict[str, Any]:
        """A description (not a loadable table: a policy is code)."""
        return {"kind": self.kind, "policy": getattr(self.policy, "__name__", repr(self.policy)),
                "initial": self.initial.as_dict(), "every": self.every}  # fmt: skip
