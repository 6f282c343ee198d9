"""How a number read off a printed figure is measured on a run: one function per metric.

Each metric is registered under its name with :func:`metric`; :func:`measure` looks the
reading's metric up in :data:`METRICS` and applies it to a :class:`~rollerracer.paper.panels.
PanelRun`. A metric returns NaN when the run does not have the number (e.g. fewer turns than
the reading's ``index``). The names are those of ``data/paper_readings.toml``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol

import numpy as np

from ..errors import InvalidParameterError
from .panels import PanelRun, fragment_spans

__all__ = ["METRICS", "ReadingLike", "metric", "measure", "window_mask"]


class ReadingLike(Protocol):
    """What a metric reads of a :class:`~rollerracer.paper.readings.Reading`.

    A protocol rather than the class: ``readings`` checks a reading's metric against
    :data:`METRICS`, so it imports this module and this module must not import it back.
    """

    @property
    def metric(self) -> str: ...
    @property
    def quantity(self) -> str: ...
    @property
    def text(self) -> str: ...
    @property
    def time(self) -> float | None: ...
    @property
    def window(self) -> tuple[float, float] | str | None: ...
    @property
    def index(self) -> int | None: ...


Metric = Callable[[ReadingLike, PanelRun], float]
#: the registered metrics, by name, with a one-line description each
METRICS: dict[str, Metric] = {}


def metric(name: str) -> Callable[[Metric], Metric]:
    """Register the decorated function as the metric ``name``."""

    def register(func: Metric) -> Metric:
        if name in METRICS:  # pragma: no cover - a programming error
            raise ValueError(f"metric {name!r} registered twice")
        METRICS[name] = func
        return func

    return register


def measure(reading: ReadingLike, run: PanelRun) -> float:
    """The library's value of ``reading`` on ``run``: the same metric at the same time or over
    the same window as the reading (NaN when the run does not have it)."""
    try:
        func = METRICS[reading.metric]
    except KeyError:  # pragma: no cover - Reading checks its metric
        raise InvalidParameterError(f"unknown metric {reading.metric!r}") from None
    return float(func(reading, run))


def window_mask(reading: ReadingLike, run: PanelRun) -> np.ndarray:
    """The samples of ``run`` inside the reading's window (all of them without a window)."""
    t = run.traj.t
    window = reading.window
    if window is None:
        return np.ones_like(t, dtype=bool)
    if isinstance(window, str):
        if window == "late":
            lo, hi = 0.5 * t[-1], t[-1]
        else:
            a, b = fragment_spans(run)
            lo, hi = a if window == "fragment_a" else b
    else:
        lo, hi = window
    return (t >= lo) & (t <= hi)


def _column(reading: ReadingLike, run: PanelRun) -> tuple[np.ndarray, np.ndarray]:
    if reading.quantity == "P":
        raise InvalidParameterError(
            f"metric {reading.metric!r} does not apply to the position P ({reading.text!r})"
        )
    return np.asarray(run.traj.t), np.asarray(getattr(run.traj, reading.quantity))


def _in_window(reading: ReadingLike, run: PanelRun) -> tuple[np.ndarray, np.ndarray]:
    t, q = _column(reading, run)
    mask = window_mask(reading, run)
    return t[mask], q[mask]


def _around(reading: ReadingLike, run: PanelRun, half: float) -> np.ndarray:
    t, q = _column(reading, run)
    return q[(t >= reading.time - half) & (t <= reading.time + half)]


def _local_maxima(values: np.ndarray) -> int:
    d = np.diff(values)
    return int(np.count_nonzero((d[:-1] > 0) & (d[1:] <= 0)))


def _upward_crossings(t: np.ndarray, values: np.ndarray) -> np.ndarray:
    i = np.nonzero((values[:-1] < 0) & (values[1:] >= 0))[0]
    return t[i] - values[i] * (t[i + 1] - t[i]) / (values[i + 1] - values[i])


def _mean(t: np.ndarray, q: np.ndarray) -> float:
    return float(np.trapezoid(q, t) / (t[-1] - t[0]))


@metric("value")
def _value(reading: ReadingLike, run: PanelRun) -> float:
    """The quantity at ``time`` (linear interpolation)."""
    t, q = _column(reading, run)
    return float(np.interp(reading.time, t, q))


@metric("peak")
def _peak(reading: ReadingLike, run: PanelRun) -> float:
    """The largest value within T/3 of ``time``."""
    return float(_around(reading, run, run.problem.control.period / 3).max())


@metric("trough")
def _trough(reading: ReadingLike, run: PanelRun) -> float:
    """The smallest value within T/3 of ``time``."""
    return float(_around(reading, run, run.problem.control.period / 3).min())


@metric("amplitude")
def _amplitude(reading: ReadingLike, run: PanelRun) -> float:
    """The largest |value| within half a period of ``time``."""
    return float(np.abs(_around(reading, run, run.problem.control.period / 2)).max())


@metric("mean")
def _period_mean(reading: ReadingLike, run: PanelRun) -> float:
    """The mean over one whole period around ``time``, the period clipped to the run."""
    t, q = _column(reading, run)
    T = run.problem.control.period
    lo, hi = reading.time - T / 2, reading.time + T / 2
    lo, hi = max(t[0], min(lo, t[-1] - T)), min(t[-1], max(hi, t[0] + T))
    m = (t >= lo) & (t <= hi)
    return _mean(t[m], q[m])


@metric("min")
def _min(reading: ReadingLike, run: PanelRun) -> float:
    """The smallest value over the window."""
    return float(_in_window(reading, run)[1].min())


@metric("max")
def _max(reading: ReadingLike, run: PanelRun) -> float:
    """The largest value over the window."""
    return float(_in_window(reading, run)[1].max())


@metric("abs_max")
def _abs_max(reading: ReadingLike, run: PanelRun) -> float:
    """The largest |value| over the window."""
    return float(np.abs(_in_window(reading, run)[1]).max())


@metric("mean_over")
def _mean_over(reading: ReadingLike, run: PanelRun) -> float:
    """The time mean over the window."""
    return _mean(*_in_window(reading, run))


@metric("local_maxima")
def _count_maxima(reading: ReadingLike, run: PanelRun) -> float:
    """The number of local maxima over the window."""
    return float(_local_maxima(_in_window(reading, run)[1]))


@metric("ripples")
def _ripples(reading: ReadingLike, run: PanelRun) -> float:
    """The number of ripples over the window: local maxima of the slope."""
    tw, qw = _in_window(reading, run)
    return float(_local_maxima(np.gradient(qw, tw)))


@metric("cycles")
def _cycles(reading: ReadingLike, run: PanelRun) -> float:
    """The number of upward crossings of the window's mean."""
    tw, qw = _in_window(reading, run)
    return float(len(_upward_crossings(tw, qw - _mean(tw, qw))))


@metric("zero_spacing")
def _zero_spacing(reading: ReadingLike, run: PanelRun) -> float:
    """The mean spacing of the upward zero crossings over the window."""
    zeros = _upward_crossings(*_in_window(reading, run))
    return float(np.mean(np.diff(zeros))) if len(zeros) > 1 else math.nan


@metric("turn_x")
def _turn_x(reading: ReadingLike, run: PanelRun) -> float:
    """x of the hinge at turn number ``index`` (1 = first); NaN with fewer turns."""
    k = (reading.index or 1) - 1
    if k >= len(run.turns):
        return math.nan
    return float(np.interp(run.turns[k], run.traj.t, run.traj.x))


def _disc(reading: ReadingLike, run: PanelRun) -> tuple[float, float, float]:
    if reading.quantity != "P":
        raise InvalidParameterError(
            f"metric {reading.metric!r} applies to the position P only ({reading.text!r})"
        )
    mask = window_mask(reading, run)
    x, y = np.asarray(run.traj.x)[mask], np.asarray(run.traj.y)[mask]
    cx, cy = (x.min() + x.max()) / 2, (y.min() + y.max()) / 2
    return float(cx), float(cy), float(np.max(np.hypot(x - cx, y - cy)))


@metric("centre_x")
def _centre_x(reading: ReadingLike, run: PanelRun) -> float:
    """x of the centre of the path's bounding box over the window."""
    return _disc(reading, run)[0]


@metric("centre_y")
def _centre_y(reading: ReadingLike, run: PanelRun) -> float:
    """y of the centre of the path's bounding box over the window."""
    return _disc(reading, run)[1]


@metric("radius")
def _radius(reading: ReadingLike, run: PanelRun) -> float:
    """Radius of the smallest disc about the box centre that holds the path in the window."""
    return _disc(reading, run)[2]
