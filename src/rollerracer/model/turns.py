"""Turning times of the motion: where the racer's direction of travel along its axis reverses.

The definition, written once: the displacement of the hinge P over period n,
d_n = P(t_start + (n+1)T) - P(t_start + nT), is attributed to the middle of that period; the
mean direction of motion is the principal axis of the d_n (the line e maximising
sum (d_n . e)^2, sign-free); the racer turns where d_n . e changes sign, at the time where the
straight line through consecutive (midpoint, d_n . e) crosses zero.  The paper's turns
(Figs. 3, 4: the frictionless racer travelling back and forth) are these.

:func:`turns_of_run` applies it to a sampled run (P at the period starts interpolated linearly
between samples, exact where the samples contain them); ``simulate`` records the result as
``turn`` events of frictionless periodic runs, and the paper's panels read them.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["motion_axis", "turn_times_from_positions", "turns_of_displacements", "turns_of_run"]

#: a run needs this many complete periods for its turns to be defined (two displacements)
MIN_PERIODS = 3


def motion_axis(displacements: np.ndarray) -> float:
    """Angle of the principal axis of the displacements: arg(sum D^2)/2 (sign-free)."""
    D = np.asarray(displacements, dtype=complex)
    return 0.5 * float(np.angle(np.sum(D * D)))


def turns_of_displacements(D: np.ndarray, period: float, axis: float | None = None,
                           t_start: float = 0.0) -> np.ndarray:  # fmt: skip
    """Turn times from the per-period displacements ``D`` (complex x + i y) of the periods
    starting at t_start + nT (see the module docstring)."""
    D = np.asarray(D, dtype=complex)
    if D.size < 2:
        return np.zeros(0)
    theta = motion_axis(D) if axis is None else axis
    p = (D * np.exp(-1j * theta)).real
    i = np.flatnonzero(np.signbit(p[:-1]) != np.signbit(p[1:]))
    f = p[i] / (p[i] - p[i + 1])
    return t_start + (i + 0.5 + f) * period


def turn_times_from_positions(z: np.ndarray, period: float, axis: float | None = None,
                              t_start: float = 0.0) -> np.ndarray:
    """Turn times from the positions z_n = x + i y of P at the period starts t_start + nT.

    The displacement of period n is attributed to its midpoint; a turn is a sign change of
    its projection on the axis (default: the principal axis), timed by linear interpolation.
    """
    return turns_of_displacements(np.diff(np.asarray(z, dtype=complex)), period, axis, t_start)


def turns_of_run(t: np.ndarray, x: np.ndarray, y: np.ndarray, period: float,
                 t_start: float | None = None) -> tuple[np.ndarray, float | None]:
    """(turn times, axis angle) of a sampled run: P at the period starts t_start + nT within
    the run (t_start: the run's first time), interpolated linearly between the samples.

    Returns no turns (and axis None) when the run holds fewer than :data:`MIN_PERIODS`
    complete periods, more periods than samples (positions interpolated between samples a
    period or more apart say nothing about a period's displacement), or P does not move.
    """
    t = np.asarray(t, dtype=float)
    start = float(t[0]) if t_start is None else float(t_start)
    periods = (float(t[-1]) - start) / period
    if not (MIN_PERIODS <= periods <= t.size):
        return np.zeros(0), None
    n = int(math.floor(periods + 1e-9))
    starts = start + np.arange(n + 1) * period
    z = np.interp(starts, t, x) + 1j * np.interp(starts, t, y)
    D = np.diff(z)
    if not np.any(D):
        return np.zeros(0), None
    axis = motion_axis(D)
    return turns_of_displacements(D, period, axis, start), axis
