"""What the hinge motor costs: work, power and energy per period, and the cost of transport.

From the energy columns of a trajectory (torque, power, kinetic_energy, work, dissipated;
:mod:`rollerracer.model.hinge`):

* with friction, on the periodic attractor (a run of one period from v1 = Q(0), the periodic
  solution at phase 0): the work of the hinge per period equals the energy dissipated per
  period (T is periodic), the mean power is that work over T;
* without friction, over the first period from the given start: the work per period equals
  the growth of the kinetic energy over the period (nothing is dissipated);
* the cost of transport: hinge work per distance travelled by the hinge P over the period;
* the positive work, the integral of max(tau phi', 0): what a motor that cannot recover
  energy spends (composite trapezoid rule on 1025 samples per period: max(., 0) has kinks);
* the RMS torque sqrt(<tau^2>) (the thermal load of a motor) and the period mean of v1, the
  speed at which these numbers hold.

The operating point (:func:`attractor_energy`, :func:`floor_energy`): where the racer actually
runs -- the periodic attractor (viscous friction), the terminal speed on a Coulomb floor
(the stick/slip attractor of :func:`rollerracer.analysis.skidding.speed_law_run`), or none
(frictionless: the speed grows by the same amount every period, and the work of the period
that starts at phase-0 speed u is exactly linear in u, :func:`growth_law`).

:func:`per_period_energy` reduces a whole run to per-period arrays (peak and RMS torque, mean
power, positive work against the period's mean v1): the torque-speed curve of
``rollerracer plot --quantity torque_speed``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import InvalidParameterError
from ..model.hinge import Hinge
from ..model.model import Model
from ..simulation import simulate
from ..trajectory import Trajectory
from ..units import unit
from .skidding import speed_law_run

__all__ = [
    "period_energy",
    "energy_of_run",
    "attractor_energy",
    "floor_energy",
    "growth_law",
    "per_period_energy",
    "energy_units",
    "POSITIVE_WORK_SAMPLES",
    "FLOOR_SAMPLES_PER_PERIOD",
    "OPERATING_POINTS",
]

#: samples per period for the positive work
POSITIVE_WORK_SAMPLES = 1025


#: samples per period of the stick/slip run behind :func:`floor_energy` (peak torque and
#: positive work are read from them; work and dissipation are running integrals, exact)
FLOOR_SAMPLES_PER_PERIOD = 256
#: the first word of ``energy["operating_point"]``
OPERATING_POINTS = ("attractor", "terminal speed", "none")


def _columns(run: Any) -> dict[str, np.ndarray | None]:
    """The arrays the energy quantities need, from a Trajectory or a stick/slip ``SkidRun``.

    ``skid`` (the energy dissipated by skidding since t = 0) is None for a run without it.
    """
    if isinstance(run, Trajectory):
        skid = run["skid_dissipation"] if "skid_dissipation" in run.columns else None
        return {"t": run.t, "torque": run["torque"], "power": run["power"], "work": run["work"],
                "dissipated": run["dissipated"], "kinetic": run["kinetic_energy"], "skid": skid,
                "v1": run.v1, "x": run.x, "y": run.y}  # fmt: skip
    return {"t": run.t, "torque": run.tau, "power": run.tau * run.dphi, "work": run.hinge_work,
            "dissipated": run.viscous, "kinetic": run.kinetic, "skid": run.skidding,
            "v1": run.v1, "x": run.x, "y": run.y}  # fmt: skip


def energy_of_run(traj: Any, start: int = 0, stop: int | None = None) -> dict[str, Any]:
    """Energy quantities between samples ``start`` and ``stop`` (default: the whole run).

    ``traj`` is a Trajectory with the energy columns (or a stick/slip ``SkidRun``).  On a
    Coulomb floor the energy dissipated by skidding is ``skid_dissipated`` and enters the
    balance: work = dissipated + skid_dissipated + kinetic_energy_gain.
    """
    c = _columns(traj)
    stop = len(c["t"]) - 1 if stop is None else stop
    s = slice(start, stop + 1)
    t = c["t"][s]
    work = float(c["work"][stop] - c["work"][start])
    dissipated = float(c["dissipated"][stop] - c["dissipated"][start])
    skid = 0.0 if c["skid"] is None else float(c["skid"][stop] - c["skid"][start])
    gain = float(c["kinetic"][stop] - c["kinetic"][start])
    positive = float(np.trapezoid(np.maximum(c["power"][s], 0.0), t))
    distance = float(math.hypot(c["x"][stop] - c["x"][start], c["y"][stop] - c["y"][start]))
    duration = float(t[-1] - t[0])
    result = {
        "duration": duration,
        "work": work,
        "dissipated": dissipated,
        "kinetic_energy_gain": gain,
        "energy_balance_error": work - dissipated - skid - gain,
        "positive_work": positive,
        "mean_power": work / duration,
        "mean_positive_power": positive / duration,
        "peak_torque": float(np.max(np.abs(c["torque"][s]))),
        "rms_torque": float(math.sqrt(np.trapezoid(c["torque"][s] ** 2, t) / duration)),
        "mean_v1": float(np.trapezoid(c["v1"][s], t) / duration),
        "distance": distance,
        "cost_of_transport": work / distance if distance > 0 else None,
        "positive_cost_of_transport": positive / distance if distance > 0 else None,
    }
    if c["skid"] is not None:
        result["skid_dissipated"] = skid
    return result


def period_start_indices(t: np.ndarray, period: float,
                         t_range: tuple[float, float] | None = None) -> np.ndarray:
    """Indices of the samples at the period starts kT of every complete period in ``t_range``
    (default: the whole run); a period start that is not a sample is an error."""
    t = np.asarray(t, dtype=float)
    lo, hi = (float(t[0]), float(t[-1])) if t_range is None else map(float, t_range)
    tol = 1e-9 * period
    first = math.ceil(lo / period - 1e-9)
    last = math.floor(hi / period + 1e-9)
    starts = np.arange(first, last + 1) * period
    if starts.size < 2:
        raise InvalidParameterError(
            f"the time window [{lo:g}, {hi:g}] holds no complete period of the control "
            f"(T = {period:g})")
    index = np.clip(np.searchsorted(t, starts - tol), 0, t.size - 1)
    off = np.abs(t[index] - starts) > tol
    if np.any(off):
        raise InvalidParameterError(
            f"the period start t = {starts[np.argmax(off)]:g} is not a sample of the run: "
            "sample it at a whole number of points per period from t = 0")
    return index


def per_period_energy(traj: Any, period: float | None = None,
                      t_range: tuple[float, float] | None = None) -> dict[str, np.ndarray]:
    """Per-period arrays along a run: one entry per complete period [kT, (k+1)T] in
    ``t_range``, each the :func:`energy_of_run` value of that period.

    Keys: ``t_start``, ``mean_v1`` (the period mean of v1: the speed of the period),
    ``peak_torque``, ``rms_torque``, ``work``, ``mean_power``, ``positive_work``.  The period
    starts must be samples (:func:`period_start_indices`); peak, RMS and positive work are
    read from the samples, so sample densely (a hundred points per period or more).
    """
    c = _columns(traj)
    period = float(traj.control.period) if period is None else float(period)
    index = period_start_indices(c["t"], period, t_range)
    keys = ("mean_v1", "peak_torque", "rms_torque", "work", "mean_power", "positive_work")
    rows = [energy_of_run(traj, int(a), int(b)) for a, b in zip(index[:-1], index[1:], strict=True)]
    out = {"t_start": np.asarray(c["t"])[index[:-1]].astype(float)}
    out.update({k: np.array([r[k] for r in rows], dtype=float) for k in keys})
    return out


_ENERGY_DIMENSIONS = {"torque": "torque", "power": "power", "work": "energy", "speed": "speed",
                      "time": "time"}  # fmt: skip


def energy_units(physical: bool | str) -> dict[str, str]:
    """Units of torque, power, work, speed and time in a unit system (``"SI"``,
    ``"dimensionless"``; ``True`` means SI, the physical presets' system, ``False`` the
    paper's), from :mod:`rollerracer.units`."""
    system = physical if isinstance(physical, str) else ("SI" if physical else "dimensionless")
    return {key: unit(dimension, system) for key, dimension in _ENERGY_DIMENSIONS.items()}


def period_energy(params, control, v1_start: float, psi_start: float = 0.0, *,
                  rtol: float = 1e-12, samples: int = POSITIVE_WORK_SAMPLES) -> dict[str, Any]:
    """Energy quantities of one period from phase 0 with v1(0) = ``v1_start``.

    With friction and ``v1_start`` = Q(0) this is one period on the attractor.  The run uses
    the ODE engine at ``rtol`` (atol = rtol / 100) with ``samples`` samples (the positive work
    is a trapezoid rule on them; the other entries do not depend on the sampling).
    """
    run = simulate(params, control, control.period, v1_0=v1_start, psi_0=psi_start,
                   engine="ode", rtol=rtol, atol=rtol / 100, samples=samples)  # fmt: skip
    result = energy_of_run(run)
    result["v1_start"] = float(v1_start)
    return result


def growth_law(params, control, speed_gain: float) -> tuple[float, float]:
    """(slope, intercept) of the hinge work over the period that starts at phase-0 speed u,
    work(u) = slope u + intercept, for the frictionless racer.

    Without friction the work of a period is the growth of T; at the period starts phi and
    phi' are those of phase 0 and v1 grows by ``speed_gain`` (Proposition 1: -k T) each period,
    so work(u) = T(u + gain) - T(u) with T(v1) quadratic in v1 at phase 0: exactly linear in u.
    """
    hinge = Hinge(Model(params))
    phi0, dphi0 = float(control.phi(0.0)), float(control.dphi(0.0))

    def energy(v1: float) -> float:
        return float(hinge.kinetic_energy(phi0, dphi0, v1))

    gain = float(speed_gain)
    intercept = energy(gain) - energy(0.0)
    return energy(1.0 + gain) - energy(1.0) - intercept, intercept


def attractor_energy(params, control, viscous_result=None, v1_0: float = 0.0,
                     speed_gain: float | None = None, **run_options: Any) -> dict[str, Any]:
    """The ``energy`` entry of :func:`rollerracer.analysis.summary.analyze` (no floor).

    With friction (``viscous_result`` given): one period on the periodic attractor, from
    v1 = Q(0) -- the operating point.  Without friction: the first period from ``v1_0``; there
    is no operating point, and with ``speed_gain`` (the speed gain per period) the growth law
    of the work per period (:func:`growth_law`) is added as ``work_per_period_slope`` and
    ``work_per_period_intercept``.  The dict has the keys of :func:`energy_of_run` plus
    ``"operating_point"`` and ``"where"`` saying which period it is.  ``run_options``
    (rtol, samples) go to :func:`period_energy`.
    """
    if viscous_result is not None:
        result = period_energy(params, control, viscous_result.v1_periodic_at_phase0,
                               **run_options)
        result["operating_point"] = "attractor"
        result["where"] = "one period on the periodic attractor (from v1 = Q(0))"
    else:
        result = period_energy(params, control, v1_0, **run_options)
        result["operating_point"] = (
            "none (the frictionless racer speeds up without bound: the energy is given over "
            "the first period and per period at speed u by work_per_period(u) = "
            "slope u + intercept, u = v1 at the period's start)")
        result["where"] = "the first period from v1_0 (no friction: work = growth of T)"
        if speed_gain is not None:
            slope, intercept = growth_law(params, control, speed_gain)
            result["work_per_period_slope"] = slope
            result["work_per_period_intercept"] = intercept
    return result


def floor_energy(params, control, friction, *, periods: int = 300, v1_0: float = 0.0,
                 phi_0: float | None = None, dphi_0: float | None = None
                 ) -> dict[str, Any]:
    """The hinge's energy on a Coulomb floor, over the last of ``periods`` periods of the
    stick/slip run of :func:`~rollerracer.analysis.skidding.speed_law_run` (the same run
    classifies the speed): at the terminal speed when the speed settled.

    Returns the keys of :func:`energy_of_run` (``mean_v1`` is then the speed law's terminal
    speed) plus ``operating_point``, ``where`` and ``speed_law`` (its dict).  ``params`` must
    be physical.
    """
    law, run = speed_law_run(params, control, friction, periods=periods, v1_0=v1_0,
                             phi_0=phi_0, dphi_0=dphi_0,
                             samples_per_period=FLOOR_SAMPLES_PER_PERIOD)  # fmt: skip
    per = FLOOR_SAMPLES_PER_PERIOD
    result = energy_of_run(run, (periods - 1) * per, periods * per)
    result["v1_start"] = float(run.v1[(periods - 1) * per])
    if law.kind == "terminal":
        result["operating_point"] = f"terminal speed on a Coulomb floor mu={friction.mu:g}"
        result["where"] = (f"the last of {periods} periods of the stick/slip run (the speed "
                           "settled: the stick/slip attractor)")  # fmt: skip
    else:
        result["operating_point"] = (
            f"none (on the Coulomb floor mu={friction.mu:g} the speed law is "
            f"'{law.kind}': no terminal speed within {periods} periods)")
        result["where"] = f"the last of {periods} periods of the stick/slip run"
    result["speed_law"] = law.as_dict()
    return result


def torque_run_summary(params, control, t_end: float, state=None) -> dict[str, Any]:
    """``rollerracer analyze`` for a torque- or servo-driven hinge: one run to ``t_end``.

    Returns the end state, the range of phi, the energy of the whole run and of its last full
    period (keys of :func:`energy_of_run`), and the control echoed.
    """
    run = simulate(params, control, t_end, state, rtol=1e-12, atol=1e-14,
                   samples=max(2001, int(64 * t_end / control.period) + 1))  # fmt: skip
    data: dict[str, Any] = {
        "engine": run.engine,
        "period": float(control.period),
        "t_end": float(run.t[-1]),
        "v1_end": float(run.v1[-1]),
        "x_end": float(run.x[-1]),
        "y_end": float(run.y[-1]),
        "phi_min": float(np.min(run.phi)),
        "phi_max": float(np.max(run.phi)),
        "whole_run": energy_of_run(run),
    }
    if run.t[-1] >= control.period:
        start = int(np.searchsorted(run.t, run.t[-1] - control.period))
        data["last_period"] = energy_of_run(run, start)
    data["control"] = control.as_dict()
    data["params"] = params.as_dict()
    return data
