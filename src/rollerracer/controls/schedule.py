"""A schedule of gait segments joined smoothly: the control a planner or a policy produces.

A :class:`Schedule` runs its segments one after the other, each an angle control (a harmonic or
Fourier gait, a :class:`~rollerracer.controls.periodic.Hold`) for a number of its periods or a
duration, each started at its own phase 0. A jump in φ' makes v1 jump (the reduced equation
has φ'' in it), so consecutive segments are *blended*: over the first ``blend`` time units of
segment k,

    φ = (1 - s) φ_{k-1} + s φ_k,    s(u) = 10u³ - 15u⁴ + 6u⁵,   u = (t - t_k) / blend,

with the previous gait running on through the blend. s, s', s'' vanish at u = 0 and s = 1,
s' = s'' = 0 at u = 1, so φ, φ' and φ'' are continuous at both ends of every blend. After the
last segment's span, its gait goes on for ever.

In TOML::

    [control]
    kind = "schedule"
    blend = 0.5                 # optional; default: half the incoming segment's period
                                # (a segment may give its own blend)
    [[control.segments]]
    kind = "harmonic"
    alpha = 0.3
    Omega = 6.0
    periods = 10
    [[control.segments]]
    kind = "hold"
    angle = 0.0
    duration = 2.0
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validate import check_keys, positive
from ..errors import ConfigError, InvalidParameterError
from .base import (
    AngleControl,
    TorqueControl,
    check_control_table,
    control_from_mapping,
    register_control,
)

__all__ = ["Segment", "Schedule", "TorqueSegment", "TorqueSchedule", "MAX_SEGMENTS"]

#: the most segments a schedule may have (each is evaluated on every call: a work budget)
MAX_SEGMENTS = 10_000

# max |s'(u)| = 15/8 at u = 1/2 and max |s''(u)| = 10/sqrt(3) at u = (3 - sqrt(3))/6
_DS_MAX = 15.0 / 8.0
_DDS_MAX = 10.0 / math.sqrt(3.0)


@dataclass(frozen=True)
class Segment:
    """One gait of a schedule, for ``periods`` of its periods or for ``duration``.

    Exactly one of ``periods`` and ``duration`` is given (a :class:`Hold` has only a duration
    that means anything, but ``periods`` of its nominal period is accepted too). ``blend``, if
    given, is the blend time into this segment (else the schedule's).
    """

    control: AngleControl
    periods: float | None = None
    duration: float | None = None
    blend: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.control, AngleControl):
            raise InvalidParameterError(
                f"a schedule's segment must be an angle control, got {self.control!r}"
            )
        if (self.periods is None) == (self.duration is None):
            raise InvalidParameterError(
                "a segment gives periods or duration, exactly one of them; got "
                f"periods={self.periods!r}, duration={self.duration!r}"
            )
        if self.periods is not None:
            object.__setattr__(self, "periods", positive("periods", self.periods))
        else:
            object.__setattr__(self, "duration", positive("duration", self.duration))
        if self.blend is not None:
            object.__setattr__(self, "blend", positive("blend", self.blend))
        if not math.isfinite(self.length):
            raise InvalidParameterError(f"a segment's length must be finite, got {self.length!r}")

    @property
    def length(self) -> float:
        """How long the segment runs."""
        if self.duration is not None:
            return float(self.duration)
        return float(self.periods) * float(self.control.period)

    def as_dict(self) -> dict[str, Any]:
        """The gait's table with ``periods`` or ``duration`` added."""
        extra = {"periods": self.periods} if self.periods is not None else \
            {"duration": self.duration}
        if self.blend is not None:
            extra["blend"] = self.blend
        return {**self.control.as_dict(), **extra}

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str = "") -> Segment:
        """A segment from its table (a gait table plus periods or duration)."""
        if not isinstance(data, Mapping):
            raise ConfigError(f"{where}: a segment must be a table, got {data!r}")
        data = dict(data)
        periods, duration = data.pop("periods", None), data.pop("duration", None)
        blend = data.pop("blend", None)
        check_control_table(data, where, angle_only=True)
        return cls(control_from_mapping(data, where), periods=periods, duration=duration,
                   blend=blend)  # fmt: skip


def _smoothstep(u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s, ds/du, d²s/du² of the quintic 10u³ - 15u⁴ + 6u⁵."""
    s = u**3 * (10.0 + u * (-15.0 + 6.0 * u))
    ds = 30.0 * u**2 * (1.0 - u) ** 2
    dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u)
    return s, ds, dds


@register_control
@dataclass(frozen=True)
class Schedule(AngleControl):
    """Gait segments run one after the other, joined by C² blends (module docstring).

    Attributes
    ----------
    segments
        the segments, in order (at least one).
    blend
        the blend time at each junction (> 0, at most the incoming segment's length);
        None: half the incoming segment's length or period, the shorter.
    """

    kind = "schedule"

    segments: tuple[Segment, ...]
    blend: float | None = None

    def __post_init__(self) -> None:
        segments = self.segments
        if isinstance(segments, Segment) or not isinstance(segments, Sequence) or not segments:
            raise InvalidParameterError(
                f"a schedule needs a non-empty sequence of segments, got {segments!r}"
            )
        if len(segments) > MAX_SEGMENTS:
            raise InvalidParameterError(
                f"a schedule may have at most {MAX_SEGMENTS} segments, got {len(segments)}"
            )
        segments = tuple(segments)
        for segment in segments:
            if not isinstance(segment, Segment):
                raise InvalidParameterError(f"a schedule's segments must be Segment, got "
                                            f"{segment!r}")  # fmt: skip
        object.__setattr__(self, "segments", segments)
        if self.blend is not None:
            object.__setattr__(self, "blend", positive("blend", self.blend))
        for k, segment in enumerate(segments[1:], start=1):
            if self._blend_of(k) > segment.length * (1 + 1e-12):
                raise InvalidParameterError(
                    f"blend = {self._blend_of(k)!r} is longer than segment {k + 1} "
                    f"({segment.length:.6g}); shorten the blend or lengthen the segment"
                )

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str = "") -> Schedule:
        """From ``kind = "schedule"``, an optional ``blend`` and ``[[control.segments]]``."""
        data = dict(data)
        check_keys(data, ("kind", "segments", "blend"), "key(s) for a schedule control", where)
        segments = data.get("segments")
        if not isinstance(segments, list) or not segments:
            raise ConfigError(
                f"{where + ': ' if where else ''}a schedule needs [[control.segments]] tables, "
                f"got {segments!r}"
            )
        if len(segments) > MAX_SEGMENTS:
            raise ConfigError(f"{where}: a schedule may have at most {MAX_SEGMENTS} segments, "
                              f"got {len(segments)}")  # fmt: skip
        built = tuple(Segment.from_mapping(s, f"{where} segment {i + 1}".strip())
                      for i, s in enumerate(segments))  # fmt: skip
        return cls(built, blend=data.get("blend"))

    def as_dict(self) -> dict[str, Any]:
        """``{"kind": "schedule", "blend": ..., "segments": [...]}`` (blend only when set)."""
        out: dict[str, Any] = {"kind": self.kind}
        if self.blend is not None:
            out["blend"] = self.blend
        out["segments"] = [s.as_dict() for s in self.segments]
        return out

    # -- timing ----------------------------------------------------------------------------
    @functools.cached_property
    def starts(self) -> np.ndarray:
        """The start time of each segment (the first at 0; read-only, computed once: the
        engines evaluate the schedule at every step)."""
        lengths = [s.length for s in self.segments]
        out = np.concatenate([[0.0], np.cumsum(lengths[:-1])])
        out.setflags(write=False)
        return out

    @property
    def duration(self) -> float:
        """The sum of the segments' lengths (the last gait goes on after it)."""
        return float(sum(s.length for s in self.segments))

    @property
    def period(self) -> float:
        """Not periodic: its time scale is its duration."""
        return self.duration

    def _blend_of(self, k: int) -> float:
        incoming = self.segments[k]
        if incoming.blend is not None:
            return float(incoming.blend)
        if self.blend is not None:
            return float(self.blend)
        return 0.5 * min(incoming.length, float(incoming.control.period))

    def _evaluate(self, t: ArrayLike, order: int) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        flat = t.reshape(-1)
        starts = self.starts
        index = np.clip(np.searchsorted(starts, flat, side="right") - 1, 0, len(starts) - 1)
        out = np.empty_like(flat)
        derivative = ("phi", "dphi", "ddphi")
        for k in np.unique(index).tolist():  # only the segments running at some t
            segment = self.segments[k]
            mask = index == k
            local = flat[mask] - starts[k]
            value = getattr(segment.control, derivative[order])(local)
            if k > 0:
                tau = self._blend_of(k)
                inside = local < tau
                if np.any(inside):
                    value = np.array(value, dtype=float, copy=True).reshape(-1)
                    value[inside] = self._blended(k, local[inside], tau, order)
            out[mask] = value
        return out.reshape(t.shape)

    def _blended(self, k: int, local: np.ndarray, tau: float, order: int) -> np.ndarray:
        prev, new = self.segments[k - 1].control, self.segments[k].control
        prev_local = local + (self.starts[k] - self.starts[k - 1])
        s, ds, dds = _smoothstep(local / tau)
        ds, dds = ds / tau, dds / tau**2
        p, n = prev.phi(prev_local), new.phi(local)
        if order == 0:
            return (1 - s) * p + s * n
        p1, n1 = prev.dphi(prev_local), new.dphi(local)
        if order == 1:
            return (1 - s) * p1 + s * n1 + ds * (n - p)
        p2, n2 = prev.ddphi(prev_local), new.ddphi(local)
        return (1 - s) * p2 + s * n2 + 2 * ds * (n1 - p1) + dds * (n - p)

    def phi(self, t: ArrayLike) -> np.ndarray:
        """φ(t)."""
        return self._evaluate(t, 0)

    def dphi(self, t: ArrayLike) -> np.ndarray:
        """φ'(t)."""
        return self._evaluate(t, 1)

    def ddphi(self, t: ArrayLike) -> np.ndarray:
        """φ''(t)."""
        return self._evaluate(t, 2)

    # -- rigorous bounds -------------------------------------------------------------------
    def phi_bounds(self) -> tuple[float, float] | None:
        """The hull of the segments' bounds (a blend is a convex combination of two gaits)."""
        bounds = [s.control.phi_bounds() for s in self.segments]
        if any(b is None for b in bounds):
            return None
        return min(b[0] for b in bounds), max(b[1] for b in bounds)

    def _pair_bounds(self, k: int):
        prev, new = self.segments[k - 1].control, self.segments[k].control
        values = [prev.phi_bounds(), new.phi_bounds()]
        d1 = [prev.dphi_bound(), new.dphi_bound()]
        d2 = [prev.ddphi_bound(), new.ddphi_bound()]
        if any(v is None for v in (*values, *d1, *d2)):
            return None
        width = max(v[1] for v in values) - min(v[0] for v in values)
        return width, d1, d2

    def dphi_bound(self) -> float | None:
        """max over the segments and blends of ``|φ'|`` (``|s'| <= 15/8`` per blend time)."""
        return self._bound(lambda c: c.dphi_bound(), lambda tau, width, d1, d2:
                           max(d1) + _DS_MAX / tau * width)

    def ddphi_bound(self) -> float | None:
        """max over the segments and blends of ``|φ''|`` (``|s''| <= 10/√3`` per blend time²)."""
        return self._bound(lambda c: c.ddphi_bound(), lambda tau, width, d1, d2:
                           max(d2) + 2 * _DS_MAX / tau * sum(d1) + _DDS_MAX / tau**2 * width)

    def _bound(self, of_segment, of_blend) -> float | None:
        """The largest of the segments' bounds (``of_segment(control)``) and the blends'
        (``of_blend(tau, width, d1, d2)`` from :meth:`_pair_bounds`); None if one is unknown."""
        bounds = [of_segment(s.control) for s in self.segments]
        if any(b is None for b in bounds):
            return None
        best = max(bounds)
        for k in range(1, len(self.segments)):
            pair = self._pair_bounds(k)
            if pair is None:
                return None
            best = max(best, of_blend(self._blend_of(k), *pair))
        return float(best)

    @property
    def centre(self) -> float:
        """The first segment's centre."""
        return float(self.segments[0].control.centre)


@dataclass(frozen=True)
class TorqueSegment:
    """One torque law of a :class:`TorqueSchedule`, for ``duration`` time units."""

    control: TorqueControl
    duration: float

    def __post_init__(self) -> None:
        if not isinstance(self.control, TorqueControl):
            raise InvalidParameterError(
                f"a torque schedule's segment must be a torque control, got {self.control!r}"
            )
        object.__setattr__(self, "duration", positive("duration", self.duration))

    def as_dict(self) -> dict[str, Any]:
        """The torque law's table with its ``duration``."""
        return {**self.control.as_dict(), "duration": self.duration}


@register_control
@dataclass(frozen=True)
class TorqueSchedule(TorqueControl):
    """Torque laws run one after the other, each from its own time 0 (a torque may jump: the
    hinge's φ'' jumps, φ and φ' stay continuous). After the last span its law goes on.

    In TOML: ``kind = "torque_schedule"`` and ``[[control.segments]]`` torque tables, each
    with a ``duration``.
    """

    kind = "torque_schedule"

    segments: tuple[TorqueSegment, ...]

    def __post_init__(self) -> None:
        segments = self.segments
        if not isinstance(segments, Sequence) or not segments:
            raise InvalidParameterError(
                f"a torque schedule needs a non-empty sequence of segments, got {segments!r}"
            )
        if len(segments) > MAX_SEGMENTS:
            raise InvalidParameterError(
                f"a torque schedule may have at most {MAX_SEGMENTS} segments, got "
                f"{len(segments)}"
            )
        object.__setattr__(self, "segments", tuple(segments))

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str = "") -> TorqueSchedule:
        """From ``kind = "torque_schedule"`` and ``[[control.segments]]`` with durations."""
        data = dict(data)
        check_keys(data, ("kind", "segments"), "key(s) for a torque schedule", where)
        segments = data.get("segments")
        if not isinstance(segments, list) or not segments:
            raise ConfigError(f"{where}: a torque schedule needs [[control.segments]] tables, "
                              f"got {segments!r}")  # fmt: skip
        built = []
        for i, table in enumerate(segments):
            if not isinstance(table, Mapping) or "duration" not in table:
                raise ConfigError(f"{where} segment {i + 1}: a table with a duration, got "
                                  f"{table!r}")  # fmt: skip
            table = dict(table)
            duration = table.pop("duration")
            control = control_from_mapping(table, f"{where} segment {i + 1}".strip())
            built.append(TorqueSegment(control, duration))
        return cls(tuple(built))

    def as_dict(self) -> dict[str, Any]:
        """``{"kind": "torque_schedule", "segments": [...]}``."""
        return {"kind": self.kind, "segments": [s.as_dict() for s in self.segments]}

    @property
    def starts(self) -> np.ndarray:
        """The start time of each segment (the first at 0)."""
        lengths = [s.duration for s in self.segments]
        return np.concatenate([[0.0], np.cumsum(lengths[:-1])])

    @property
    def period(self) -> float:
        """Not periodic: its time scale is the first law's period."""
        return float(self.segments[0].control.period)

    def torque(self, t: ArrayLike, phi: ArrayLike, dphi: ArrayLike) -> np.ndarray:
        """τ of the segment running at t, at its local time."""
        t = np.asarray(t, dtype=float)
        phi, dphi = np.broadcast_arrays(t, np.asarray(phi, float), np.asarray(dphi, float))[1:]
        starts = self.starts
        index = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(starts) - 1)
        out = np.empty(t.shape)
        for k, segment in enumerate(self.segments):
            mask = index == k
            if np.any(mask):
                out[mask] = segment.control.torque(t[mask] - starts[k], phi[mask], dphi[mask])
        return out
