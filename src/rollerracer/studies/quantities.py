"""The built-in quantities: every key of ``analyze()`` plus trajectory-level ones.

Groups (one computation per point, shared by its quantities):

* ``analysis`` -- :func:`rollerracer.analysis.summary.analyze` at the point (options: ``t_end``,
  the horizon of the turn times; ``engine``: ``"grid"`` (default) evaluates the quantities
  marked *grid* for a whole chunk at once with :func:`~rollerracer.analysis.grid.grid_quantities`,
  ``"point"`` calls ``analyze()`` at every point; ``max_turns``: length of ``turn_times``).
* ``trajectory`` -- one run of :func:`rollerracer.simulate` from the point's initial state to
  ``t_end`` (options ``t_end``, ``engine`` = periodic | ode | auto, ``samples_per_period``).
* ``attractor`` -- the periodic attractor with friction only (``attractor_speed``: what the
  gait optimiser maximises), cheaper than the whole ``analyze()``.
* ``slip`` -- :func:`rollerracer.analysis.slip.slip_onset` (options ``t_end``, ``mu``, ``N1``,
  ``N2``, ``include_rolling_friction``; mu, N1, N2 may be study axes).
* ``energy`` -- the hinge's work and power over one period (``energy_<key>`` for each numeric
  entry of ``analyze()``'s ``energy``, and ``distance_per_work``).
* ``skidding`` -- :func:`rollerracer.analysis.skidding.speed_law` (options ``mu``, which may
  be an axis, ``gravity``, ``periods``): the terminal speed on a floor of friction ``mu``;
  needs a base with physical parameters (``toy``) and no axis over reduced parameters.

A quantity that does not apply at a point (a key of the other regime of ``analyze()``, no turn
before the horizon, no slip) is NaN with error code 0.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..analysis.energy import attractor_energy
from ..analysis.frictionless import OMEGA_CLASS_TOL
from ..analysis.grid import grid_quantities
from ..analysis.planar import periodic_motion, turn_times_from_positions
from ..analysis.skidding import speed_law
from ..analysis.slip import slip_onset
from ..analysis.summary import analyze
from ..analysis.viscous import viscous
from ..errors import InvalidParameterError
from ..friction import Coulomb
from ..model import Model
from ..simulation import simulate
from .catalogue import (
    ERROR_CODES,
    Group,
    Option,
    Point,
    Quantity,
    boolean,
    choice,
    optional_positive_float,
    positive_float,
    positive_int,
    register_group,
    register_quantity,
)

__all__ = ["analysis_grid", "trajectory_summary", "hinge_energy", "ENERGY_KEYS", "SKID_KINDS"]

_NAN = float("nan")


def _num(value: Any) -> float:
    return _NAN if value is None else float(value)


# --- analysis ----------------------------------------------------------------------------
def _analyze(point: Point, options: Mapping[str, Any]):

    t_end = options.get("t_end") or point.t_end
    return analyze(point.params, point.control, t_end, **point.initial)


#: analyze() keys computed on the grid -> how (see analysis_grid)
_GRID_NEEDS = ("gain", "G1_mean", "G1_scale", "mean_acceleration", "multiplier",
               "v1_at_phase0", "mean_v1", "rotation")  # fmt: skip


def analysis_grid(values: Mapping[str, np.ndarray], base, options: Mapping[str, Any],
                  names: tuple[str, ...]) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The grid quantities ``names`` of the analysis group at the points ``values``.

    ``values`` holds flat arrays of the parameter and control keys that vary (the rest from
    the preset ``base``). Returns ({name: array}, error codes): singular points get code
    ``singular_control``, points the largest grid did not resolve ``unresolved``; both NaN.
    Each value is the one ``analyze()`` reports (NaN for the other regime).
    """

    n = len(next(iter(values.values())))
    model_values = {k: v for k, v in values.items() if k != "t_end"} or {
        "J1": np.full(n, base.params.J1)}
    res = grid_quantities(model_values, base.control, _GRID_NEEDS, base=base.params)
    p = res.params
    friction = (p.k1 > 0) | (p.k2 > 0)
    if res.controls is not None:
        period = 2 * math.pi / res.controls.Omega
    else:
        period = np.full(p.shape, float(base.control.period))
    if "t_end" in values:
        t_end_arr = np.asarray(values["t_end"], dtype=float)
    else:
        t_end_arr = np.full(p.shape, float(options.get("t_end") or base.t_end))
    fr = ~friction
    with np.errstate(invalid="ignore"):
        growing = np.abs(res.G1_mean) > OMEGA_CLASS_TOL * res.G1_scale
    table = {
        "period": period,
        "regime": np.where(friction, 1.0, 0.0),
        "t_end": t_end_arr,
        "speed_gain_per_period": np.where(fr, res.gain, _NAN),
        "mean_acceleration": np.where(fr, res.mean_acceleration, _NAN),
        "mean_G1": np.where(fr, res.G1_mean, _NAN),
        "omega_class": np.where(fr, growing.astype(float), _NAN),
        "k": np.where(fr, -res.gain / period, _NAN),
        "floquet_multiplier": np.where(friction, res.multiplier, _NAN),
        "v1_periodic_at_phase0": np.where(friction, res.v1_at_phase0, _NAN),
        "v1_mean": np.where(friction, res.mean_v1, _NAN),
        "rotation_per_period": np.where(friction, res.rotation, _NAN),
    }
    error = np.where(~res.valid, ERROR_CODES["singular_control"],
                     np.where(~res.converged, ERROR_CODES["unresolved"], 0)).astype(np.int8)
    bad = error != 0
    out = {}
    for name in names:
        arr = np.array(np.broadcast_to(table[name], p.shape), dtype=float)
        arr[bad] = _NAN
        out[name] = arr
    return out, error


register_group(Group(
    name="analysis",
    compute=_analyze,
    options={
        "t_end": Option(None, optional_positive_float,
                        "horizon of turn_times (default: the study's t_end)", sweepable=False),
        "engine": Option("grid", choice("grid", "point"),
                         "grid: vectorised over a chunk where supported; point: analyze() "
                         "at every point"),
        "max_turns": Option(8, positive_int, "length of the turn_times vector (NaN-padded)"),
    },
    description="analyze() at the point (closed forms and one period; no long integration)",
    grid=analysis_grid,
))


def _aq(name, long_name, units, extract=None, *, grid=False, dims=None, flags=None,
        description=""):
    register_quantity(Quantity(
        name=name, group="analysis", long_name=long_name, units=units,
        extract=extract or (lambda r, _n=name: _num(getattr(r, _n))), grid=grid, dims=dims,
        flags=flags, description=description or long_name,
    ))  # fmt: skip


def _pair(value):
    return [_NAN, _NAN] if value is None else [float(v) for v in value]


_aq("period", "period T of the control", "1", grid=True)
_aq("regime", "regime (0 frictionless, 1 viscous)", "1", lambda r: float(r.regime == "viscous"),
    grid=True, flags=("frictionless", "viscous"))
_aq("t_end", "horizon of turn_times", "1", grid=True)
_aq("speed_gain_per_period", "speed gain per period v1(t+T) - v1(t) (no friction)", "1",
    grid=True, description="Proposition 1: -k T")
_aq("mean_acceleration", "mean acceleration -k <1/P> (no friction)", "1", grid=True)
_aq("mean_G1", "<G1>, mean growth rate of omega (no friction)", "1", grid=True)
_aq("omega_class", "class of omega (0 oscillating, 1 growing; no friction)", "1",
    lambda r: _NAN if r.omega_class is None else float(r.omega_class == "growing"),
    grid=True, flags=("oscillating", "growing"))
_aq("k", "k = <B P> (no friction)", "1", grid=True)
_aq("turn_times", "turn times up to t_end (no friction; NaN-padded)", "1",
    lambda r: list(r.turn_times or ()), dims=("turn", "max_turns"))
_aq("first_turn_time_asymptotic", "first turn time from the period map (no friction)", "1",
    lambda r: _NAN if not r.turn_times else float(r.turn_times[0]))
_aq("turn_count", "number of turns up to t_end (no friction)", "1",
    lambda r: _NAN if r.turn_times is None else float(len(r.turn_times)))
_aq("floquet_multiplier", "Floquet multiplier of (2.6) (friction)", "1", grid=True)
_aq("v1_periodic_at_phase0", "v1 on the attractor at the period starts (friction)", "1",
    grid=True)
_aq("v1_mean", "mean of v1 on the attractor (friction)", "1", grid=True)
_aq("v1_min", "minimum of v1 on the attractor (friction)", "1")
_aq("v1_max", "maximum of v1 on the attractor (friction)", "1")
_aq("convergence_time", "time after which |v1 - Q| < 1e-8 (friction)", "1")
_aq("rotation_per_period", "heading change per period on the attractor (friction)", "rad",
    grid=True)
_aq("translation_per_period", "displacement of P per period on the attractor (friction)", "1",
    lambda r: _pair(r.translation_per_period), dims=("xy", 2))
_aq("circle_radius", "radius of the circle of the attractor (friction; NaN: straight)", "1")
_aq("circle_centre", "centre of that circle (friction; NaN: straight)", "1",
    lambda r: _pair(r.circle_centre), dims=("xy", 2))
_aq("drift_per_period", "displacement per period approached by the run, fixed frame (friction)",
    "1", lambda r: _pair(r.drift_per_period), dims=("xy", 2))
_aq("motion", "kind of motion (0 directed, 1 turning, 2 bounded)", "1",
    lambda r: _NAN if r.motion is None else float(("directed", "turning", "bounded")
                                                  .index(r.motion)),
    flags=("directed", "turning", "bounded"))
_aq("reversal_times", "reversals of the per-period displacement up to t_end (no friction; "
    "NaN-padded)", "1", lambda r: list(r.reversal_times or ()), dims=("reversal", "max_turns"))
_aq("motion_extent", "largest distance of P(nT) from the start up to t_end (no friction)", "1")


# --- attractor ---------------------------------------------------------------------------
def attractor_motion(params, control):
    """(rigid motion of one period on the attractor, period): only what the speed needs."""

    va = viscous(Model(params), control)
    return periodic_motion(va), va.period


register_group(Group(
    name="attractor",
    compute=lambda point, options: attractor_motion(point.params, point.control),
    description="the periodic attractor with friction and its rigid motion per period",
))
register_quantity(Quantity(
    name="attractor_speed", group="attractor",
    long_name="speed of the period starts on the attractor |d|/T (friction)", units="1",
    extract=lambda r: math.hypot(*r[0].translation) / r[1],
    description="the distance between successive period starts (phase 0) on the attractor "
    "over T: the mean speed of a straight drift; on a circle it depends on the phase",
))
register_quantity(Quantity(
    name="attractor_rotation", group="attractor",
    long_name="heading change per period on the attractor (friction)", units="rad",
    extract=lambda r: r[0].rotation,
))


# --- energy ------------------------------------------------------------------------------
def hinge_energy(params, control, v1_0: float = 0.0, **run_options: Any) -> dict[str, Any]:
    """The ``energy`` entry of ``analyze()`` at a point, without the rest of ``analyze()``:
    one period on the attractor (friction) or the first period from ``v1_0`` (none).
    ``run_options`` (rtol, samples) go to :func:`~rollerracer.analysis.energy.period_energy`."""

    if params.has_friction:
        return attractor_energy(params, control, viscous(Model(params), control),
                                **run_options)
    return attractor_energy(params, control, v1_0=v1_0, **run_options)


register_group(Group(
    name="energy",
    compute=lambda point, options: hinge_energy(point.params, point.control,
                                                point.initial.get("v1_0", 0.0)),
    description="the hinge's work and power over one period (analysis.energy): on the "
    "attractor with friction, the first period from v1_0 without",
))

#: numeric keys of analyze()'s ``energy`` dict -> (long name, units); quantity ``energy_<key>``
ENERGY_KEYS: dict[str, str] = {
    "duration": "duration of the period measured",
    "work": "hinge work over the period, int tau phi' dt",
    "dissipated": "energy dissipated by viscous friction over the period",
    "kinetic_energy_gain": "growth of the kinetic energy over the period",
    "energy_balance_error": "work - dissipated - kinetic energy gain (a check: ~0)",
    "positive_work": "positive hinge work over the period, int max(tau phi', 0) dt",
    "mean_power": "mean hinge power over the period",
    "mean_positive_power": "mean positive hinge power over the period",
    "peak_torque": "largest |tau| over the period",
    "rms_torque": "RMS hinge torque over the period, sqrt(<tau^2>)",
    "mean_v1": "period mean of v1 (the speed at which the period's energy holds)",
    "skid_dissipated": "energy dissipated by skidding over the period (Coulomb floor only)",
    "work_per_period_slope": "a of the frictionless growth law work(u) = a u + b per period",
    "work_per_period_intercept": "b of the frictionless growth law work(u) = a u + b",
    "distance": "displacement of P over the period",
    "cost_of_transport": "hinge work per distance travelled by P over the period",
    "positive_cost_of_transport": "positive hinge work per distance travelled by P",
    "v1_start": "v1 at the start of the period (Q(0) on the attractor)",
}
for _key, _long in ENERGY_KEYS.items():
    register_quantity(Quantity(
        name=f"energy_{_key}", group="energy", long_name=_long, units="1",
        extract=lambda r, _k=_key: _num(r.get(_k)), description=_long,
    ))  # fmt: skip
register_quantity(Quantity(
    name="distance_per_work", group="energy",
    long_name="distance travelled by P per unit hinge work over the period", units="1",
    extract=lambda r: _NAN if not r["work"] else r["distance"] / r["work"],
    description="the inverse of the cost of transport: what the gait optimiser's objective "
    "(c) maximises",
))


# --- trajectory --------------------------------------------------------------------------
def trajectory_summary(traj, period: float, samples_per_period: int) -> dict[str, float]:
    """mean_speed, distance, first_turn_time, v1_final of a run sampled on period starts.

    The samples are t_j = j T / m (m = ``samples_per_period``) up to t_end, plus t_end:
    distance is Simpson's rule on |(x', y')| = sqrt(v1^2 + v2^2); the turns are those of
    :func:`~rollerracer.analysis.planar.turn_times_from_positions` on the period starts.
    """
    from scipy.integrate import simpson


    t = np.asarray(traj.t)
    z = np.asarray(traj.x) + 1j * np.asarray(traj.y)
    speed = np.hypot(np.asarray(traj.v1), np.asarray(traj.v2))
    t_end = float(t[-1])
    starts = z[: (len(t) - 1) // samples_per_period * samples_per_period + 1:samples_per_period]
    turns = turn_times_from_positions(starts, period)
    return {
        "mean_speed": abs(z[-1] - z[0]) / t_end,
        "distance": float(simpson(speed, x=t)),
        "first_turn_time": float(turns[0]) if len(turns) else _NAN,
        "v1_final": float(traj.v1[-1]),
    }


def _trajectory(point: Point, options: Mapping[str, Any]):

    t_end = options.get("t_end") or point.t_end
    m = int(options["samples_per_period"])
    T = float(point.control.period)
    h = T / m
    n = int(math.floor(t_end / h * (1 + 1e-12)))
    times = h * np.arange(n + 1)
    if times[-1] < t_end * (1 - 1e-12):
        times = np.append(times, t_end)
    else:
        times[-1] = t_end
    traj = simulate(point.params, point.control, t_end, engine=options["engine"], t_eval=times,
                    **point.initial)  # fmt: skip
    return trajectory_summary(traj, T, m)


register_group(Group(
    name="trajectory",
    compute=_trajectory,
    options={
        "t_end": Option(None, optional_positive_float, "horizon (default: the study's t_end)"),
        "engine": Option("periodic", choice("periodic", "ode", "auto", "torque"),
                         "engine of simulate() (periodic: the period map; ode: DOP853; "
                         "torque: a torque-driven hinge, the default for such a base)"),
        "samples_per_period": Option(64, positive_int,
                                     "output samples per period (distance by Simpson's rule)"),
    },
    description="one run of simulate() from the point's initial state to t_end",
    torque_options={"engine": ("torque", "auto")},
))


def _tq(name, long_name, description):
    register_quantity(Quantity(name=name, group="trajectory", long_name=long_name, units="1",
                               extract=lambda r, _n=name: r[_n],
                               description=description))  # fmt: skip


_tq("mean_speed", "mean speed |(x, y)(t_end) - (x, y)(0)| / t_end",
    "displacement of the hinge P over the run divided by t_end")
_tq("distance", "length of the path of P up to t_end",
    "int_0^t_end sqrt(v1^2 + v2^2) dt (Simpson's rule on the samples)")
_tq("first_turn_time", "first turn time of the run (NaN: none)",
    "first sign change of the per-period displacement along the principal axis")
_tq("v1_final", "v1 at t_end", "the speed v1 at the end of the run")


# --- skidding ----------------------------------------------------------------------------
#: kinds of speed law of analysis.skidding.speed_law, in the order of the skid_kind codes
SKID_KINDS = ("no slip", "terminal", "growing")


def _skidding(point: Point, options: Mapping[str, Any]):

    if options.get("mu") is None:
        raise InvalidParameterError("the skidding quantities need mu (an axis mu, or "
                                    "[quantity.terminal_speed] mu = ...)")  # fmt: skip
    if point.physical is None:
        raise InvalidParameterError(
            "the skidding quantities need the masses and moments of the platforms: use a base "
            "with physical parameters (e.g. 'toy') and no axis over reduced parameters")
    return speed_law(point.physical, point.control,
                     Coulomb(options["mu"], gravity=options["gravity"]),
                     periods=int(options["periods"]),
                     v1_0=point.initial.get("v1_0", 0.0))  # fmt: skip


register_group(Group(
    name="skidding",
    compute=_skidding,
    options={
        "mu": Option(None, optional_positive_float, "Coulomb coefficient", sweepable=True),
        "gravity": Option(9.81, positive_float, "gravity g (normal loads from the masses)"),
        "periods": Option(300, positive_int, "periods integrated with skidding (>= 10)"),
    },
    description="the stick-slip run of analysis.skidding.speed_law: what becomes of the "
    "speed-up on a floor of friction coefficient mu (needs a base with physical parameters)",
))
register_quantity(Quantity(
    name="terminal_speed", group="skidding",
    long_name="terminal speed: period mean of v1 once it settles (NaN: no terminal speed)",
    units="1", extract=lambda r: _num(r.terminal_speed),
    description="speed_law's terminal_speed: the mean of v1 over the last period when the "
    "strobed speed changes by less than 1e-6 per period",
))
register_quantity(Quantity(
    name="skid_kind", group="skidding",
    long_name="speed law with skidding (0 no slip, 1 terminal, 2 growing)", units="1",
    extract=lambda r: float(SKID_KINDS.index(r.kind)), flags=SKID_KINDS,
))
register_quantity(Quantity(
    name="skid_path_speed", group="skidding",
    long_name="mean speed of the hinge along its path over the last period", units="1",
    extract=lambda r: float(r.path_speed),
))
register_quantity(Quantity(
    name="skid_slip_fraction", group="skidding",
    long_name="largest fraction of the last period that a wheel pair slips", units="1",
    extract=lambda r: max(r.slip_fraction_1, r.slip_fraction_2),
))
register_quantity(Quantity(
    name="skid_growth_exponent", group="skidding",
    long_name="p of v1(kT) ~ C k^p over the last half (no terminal speed; else NaN)", units="1",
    extract=lambda r: _num(r.growth_exponent),
))


# --- slip --------------------------------------------------------------------------------
def _slip(point: Point, options: Mapping[str, Any]):

    if options.get("mu") is None:
        raise InvalidParameterError("slip_onset needs mu (give [quantity.slip_onset] mu = ...)")
    t_end = options.get("t_end") or point.t_end
    return slip_onset(point.params, point.control, t_end, options["mu"],
                      (options["N1"], options["N2"]),
                      include_rolling_friction=options["include_rolling_friction"],
                      **point.initial)  # fmt: skip


register_group(Group(
    name="slip",
    compute=_slip,
    options={
        "t_end": Option(None, optional_positive_float, "horizon (default: the study's t_end)"),
        "mu": Option(None, optional_positive_float, "Coulomb coefficient", sweepable=True),
        "N1": Option(1.0, positive_float, "normal load on wheel pair 1", sweepable=True),
        "N2": Option(1.0, positive_float, "normal load on wheel pair 2", sweepable=True),
        "include_rolling_friction": Option(False, boolean,
                                           "compare the total horizontal force with mu N"),
    },
    description="the first time a wheel pair needs more than mu N (analysis.slip)",
))
register_quantity(Quantity(
    name="slip_onset", group="slip", long_name="first time a wheel pair needs more than mu N",
    units="1", extract=lambda r: _NAN if r is None else float(r.t),
    description="NaN with error 0: no slip before the horizon",
))
register_quantity(Quantity(
    name="slip_pair", group="slip", long_name="the wheel pair that slips first (1 or 2)",
    units="1", extract=lambda r: _NAN if r is None else float(r.pair),
))
