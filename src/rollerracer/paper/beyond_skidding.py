"""Beyond the paper: the racer on a real floor, where the wheel pairs can skid.

:func:`skidding_figure` runs the ``toy`` preset ideal and with Coulomb friction and draws the
paths (skidding stretches highlighted) and v1 of both (:func:`rollerracer.plotting.skidding.
draw_skidding`); :func:`terminal_speed_figure` draws the terminal speed over a (mu, alpha)
grid.  Both return the figure and the numbers shown, so a report can quote them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..analysis.skidding import continued_run, terminal_speed_map
from ..friction import Coulomb
from ..plotting.skidding import draw_skidding, draw_terminal_speed_map
from ..presets import preset
from ..simulation import simulate
from ..units import unit

__all__ = [
    "skidding_figure",
    "period_mean_v1",
    "terminal_speed_figure",
    "map_title",
    "MAP_MUS",
    "MAP_ALPHAS",
]

#: the grid of the terminal-speed map in docs/skidding.md
MAP_MUS = (0.1, 0.2, 0.3, 0.5, 0.8)
MAP_ALPHAS = (0.35, 0.5, 0.65, 0.8, 1.0)


def period_mean_v1(traj, periods_back: int = 1) -> float:
    """The mean of v1 over one period of ``traj``'s control, ``periods_back`` periods before
    its end (1: the last period), by the trapezoid rule on the samples in that period."""
    period = float(traj.control.period)
    stop = float(traj.t[-1]) - (periods_back - 1) * period
    keep = (traj.t >= stop - period - 1e-9 * period) & (traj.t <= stop + 1e-9 * period)
    t, v1 = np.asarray(traj.t)[keep], np.asarray(traj.v1)[keep]
    return float(np.trapezoid(v1, t) / (t[-1] - t[0]))


def skidding_figure(mu: float = 0.3, t_end: float | None = None, samples: int = 3001):
    """(Figure, numbers): the toy racer ideal and on a floor of friction ``mu`` (loads from g).

    The numbers are those of :func:`rollerracer.analysis.skidding.continued_run`, plus the
    mean of v1 over the last period and the period before (:func:`period_mean_v1`) of the
    ideal and the skidding run drawn (``v1_mean_last_period_ideal``, ``..._skidding``,
    ``v1_mean_previous_period_ideal``, ``..._skidding``).
    """

    toy = preset("toy")
    t_end = toy.t_end if t_end is None else t_end
    floor = Coulomb(mu, gravity=9.81)
    scenario = toy.scenario.replace(t_end=t_end)
    ideal = simulate(scenario, engine="ode", samples=samples)
    skid = simulate(scenario.replace(floor=floor), samples=samples)
    numbers = continued_run(toy.physical, toy.control, t_end, floor, **toy.initial).as_dict()
    for label, run in (("ideal", ideal), ("skidding", skid)):
        numbers[f"v1_mean_last_period_{label}"] = period_mean_v1(run, 1)
        numbers[f"v1_mean_previous_period_{label}"] = period_mean_v1(run, 2)
    title = (
        f"toy racer (SI units), alpha = {toy.control.alpha:g} rad at 1 Hz, mu = {mu:g}: "
        f"slip onset t = {numbers['onset_t']:.3g} s, distance lost "
        f"{numbers['distance_lost']:.3g} m of {numbers['distance_ideal']:.3g} m"
    )
    return draw_skidding(ideal, skid, title=title), numbers


def terminal_speed_figure(
    mus=MAP_MUS, alphas=MAP_ALPHAS, periods: int = 300
) -> tuple[Any, dict[str, Any]]:
    """(Figure, map data): the terminal speed of the toy racer over (mu, alpha), 1 Hz gait."""

    toy = preset("toy")
    data = terminal_speed_map(toy.physical, toy.control.Omega, mus, alphas, periods=periods)
    speed_unit = unit("speed", toy.scenario.units)
    return draw_terminal_speed_map(data, title=map_title(data, periods),
                                   speed_unit=speed_unit), data


def map_title(data: dict[str, Any], periods: int) -> str:
    """The title of the terminal-speed map (two lines)."""
    finite = np.isfinite(np.array(data["terminal_speed"], dtype=float))
    return (
        "toy racer, harmonic gait at 1 Hz, loads from g\n"
        f"terminal speed (m/s) after {periods} periods: {int(finite.sum())} of "
        f"{finite.size} settled"
    )
