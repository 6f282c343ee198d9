"""One call for the asymptotic theory of a problem: ``analyze(params, control, t_end)``.

The regime follows from the parameters: "frictionless" (k1 = k2 = 0, section 3 of the paper)
or "viscous" (k1 > 0 or k2 > 0, section 4).  Every number comes from the one-period solution
(:mod:`.period_map`) and the closed forms of :mod:`.frictionless`, :mod:`.viscous` and
:mod:`.planar`; nothing is integrated over [0, t_end].

Phase 0.  Quantities "at phase 0" are sampled at the period starts t = nT of the control
(phi(nT) = phi(0)); the rigid motion of a period is written in the body frame of platform 1
at such an instant.

The kind of motion (``motion``), computed from the period-start points z_n = P(nT) over the
complete periods of [0, t_end] (from :func:`.planar.period_displacements` without friction;
from the rigid motion of a period on the attractor with it):

* ``"directed"``: the per-period displacement keeps its sign along the mean direction of
  motion (no reversal), or, with friction, the attractor drifts in a straight line;
* ``"turning"``: it reverses, and the legs between reversals are long (their median is at
  least :data:`MIN_LEG_PERIODS` periods) and straight (median chord / length of a leg at
  least :data:`STRAIGHT_LEG`; a slow circle has 2/pi): the racer travels, turns back,
  travels (Figs 5, 6);
* ``"bounded"``: with friction, the period starts of the attractor lie on a circle (a
  rosette); without friction, the reversals come every few periods (loops, not turns) and the
  racer makes no headway: |z_N - z_0| is less than :data:`DRIFT_FRACTION` of the length of
  the polygon z_0 ... z_N.  (Loops with headway count as ``"directed"``.)

Only for ``"turning"`` are the reversals reported as ``turn_times``; ``reversal_times`` always
gives them, whatever the motion.
"""

from __future__ import annotations

import cmath
import dataclasses
import math
from dataclasses import asdict, dataclass, field

import numpy as np

from ..control import Control
from ..engines.ode import check_budget
from ..engines.periodic import DEFAULT_MAX_WORK
from ..errors import InvalidParameterError
from ..model import Model, period_map
from ..params import PhysicalParams, ReducedParams
from ..scenario import Scenario
from ..units import unit
from .energy import attractor_energy, floor_energy
from .frictionless import frictionless
from .planar import (
    asymptotic_circle_centre,
    motion_axis,
    period_displacements,
    periodic_motion,
    turn_times_from_positions,
)
from .viscous import viscous

__all__ = [
    "AnalysisResult",
    "analyze",
    "RESULT_KEYS",
    "RESULT_DIMENSIONS",
    "result_units",
    "CONVERGENCE_TOL",
    "MOTIONS",
    "MIN_LEG_PERIODS",
    "DRIFT_FRACTION",
    "STRAIGHT_LEG",
    "classify_period_starts",
    "motion_of_trajectory",
]

#: default budget of periods followed by analyze (per-period arrays of 16 bytes each)
MAX_PERIODS = 1_000_000
#: tolerance of the reported convergence time to the periodic solution (viscous regime)
CONVERGENCE_TOL = 1e-8
#: the kinds of motion of :attr:`AnalysisResult.motion`
MOTIONS = ("directed", "turning", "bounded")
#: median leg (periods between reversals) from which reversals count as turns
MIN_LEG_PERIODS = 5
#: median chord / length of the legs from which long legs count as straight
STRAIGHT_LEG = 0.8
#: headway |z_N - z_0| / (length of the polygon of period starts) below which loops are bounded
DRIFT_FRACTION = 0.5


@dataclass(frozen=True)
class AnalysisResult:
    """The asymptotic quantities of one problem.  Keys of the other regime are None.

    Attributes
    ----------
    period
        T of the control.
    regime
        "frictionless" or "viscous".
    t_end
        the horizon of ``turn_times``.
    speed_gain_per_period
        (frictionless, section 3) v1(t + T) - v1(t) at t = nT, = -k T.
    mean_acceleration
        (frictionless) lim v1(t)/t averaged over a period, = -k <1/P>.
    mean_G1
        (frictionless) <G1>, the period mean of (omega(t + T) - omega(t))/T.
    omega_class
        (frictionless) "oscillating" (<G1> = 0) or "growing".
    k
        (frictionless) <B P> with P(0) = 1.
    turn_times
        (frictionless) the turns (sign changes of the per-period displacement along the mean
        direction of motion) up to t_end when the motion is "turning"; empty otherwise
        (loops are no turns: see reversal_times).
    floquet_multiplier
        (viscous, section 4) exp(-int_0^T Phi).
    v1_periodic_at_phase0
        (viscous) Q(0).
    v1_mean
        (viscous) the mean of Q over a period.
    v1_min
        (viscous) the minimum of Q over a period.
    v1_max
        (viscous) the maximum of Q over a period.
    convergence_time
        (viscous) when ``|v1 - Q|`` stays below CONVERGENCE_TOL from v1(0) = v1_0.
    rotation_per_period
        (viscous) the rotation of the rigid motion of one period on the attractor from
        phase 0 with psi = x = y = 0.
    translation_per_period
        (viscous) its translation [dx, dy].
    circle_radius
        (viscous) radius of the circle of the period-start points (None: straight).
    circle_centre
        (viscous) its centre for the run from the given initial state (None: straight).
    drift_per_period
        (viscous) [dx, dy] in the fixed frame: the displacement per period that the period
        starts of the run from the given initial state approach (straight drift, the
        translation above turned by the limit heading at phase 0); [0, 0] on a circle.
    motion
        (module docstring) "directed", "turning" or "bounded".
    motion_basis
        one line on the numbers behind ``motion``.
    reversal_times
        sign changes of the per-period displacement along the mean direction up to t_end
        (frictionless; the same as turn_times when the motion is turning).
    motion_extent
        largest distance of a period-start point from the start up to t_end (frictionless).
    energy
        (:mod:`rollerracer.analysis.energy`) the hinge at the operating point -- peak and RMS
        torque, work, dissipated, kinetic-energy gain, mean power, positive work, distance,
        cost of transport of one period and its mean v1 -- and ``operating_point`` saying
        which: "attractor" (one period on the attractor, friction), "terminal speed on a
        Coulomb floor mu=..." (with ``floor``: the last period of the stick/slip run, and its
        ``speed_law``) or "none (...)" (no friction: the first period, and the growth law
        work_per_period(u) = slope u + intercept).
    params
        the input parameters, as a dict.
    control
        the input control, as a dict.
    initial
        the initial state (v1_0, psi_0, x_0, y_0).
    """

    period: float
    regime: str
    t_end: float
    speed_gain_per_period: float | None = None
    mean_acceleration: float | None = None
    mean_G1: float | None = None  # noqa: N815 (the paper's <G1>)
    omega_class: str | None = None
    k: float | None = None
    turn_times: tuple[float, ...] | None = None
    floquet_multiplier: float | None = None
    v1_periodic_at_phase0: float | None = None
    v1_mean: float | None = None
    v1_min: float | None = None
    v1_max: float | None = None
    convergence_time: float | None = None
    rotation_per_period: float | None = None
    translation_per_period: tuple[float, float] | None = None
    circle_radius: float | None = None
    circle_centre: tuple[float, float] | None = None
    initial: dict = field(default_factory=dict)
    drift_per_period: tuple[float, float] | None = None
    motion: str | None = None
    motion_basis: str | None = None
    reversal_times: tuple[float, ...] | None = None
    motion_extent: float | None = None
    params: dict = field(default_factory=dict)
    control: dict = field(default_factory=dict)
    energy: dict | None = None
    unit_system: str = "dimensionless"

    def units(self) -> dict[str, str]:
        """The unit of every numeric entry, in this result's unit system."""
        return result_units(self.unit_system)

    def to_dict(self) -> dict:
        """A JSON-ready dict (lists for tuples, None for keys of the other regime)."""
        data = asdict(self)
        for key in ("turn_times", "translation_per_period", "circle_centre",
                    "drift_per_period", "reversal_times"):  # fmt: skip
            if data[key] is not None:
                data[key] = [float(x) for x in data[key]]
        return data

    def notes(self) -> dict[str, str]:
        """A short explanation of each key that needs one (where it is sampled, signs)."""
        notes = {
            "speed_gain_per_period": "v1((n+1)T) - v1(nT), sampled at phase 0 (t = nT)",
            "mean_acceleration": "lim v1(t)/t",
            "mean_G1": "<G1>: period mean of (omega(t+T) - omega(t))/T",
            "v1_periodic_at_phase0": "Q(0): v1 on the attractor at phase 0 (t = nT)",
            "v1_mean": "mean of Q over a period",
            "convergence_time": f"|v1 - Q| < {CONVERGENCE_TOL:g} from then on",
            "rotation_per_period": "heading change over one period on the attractor",
            "translation_per_period": "[dx, dy] over one period on the attractor, in the body "
            "frame of platform 1 at phase 0 (t = nT)",
            "drift_per_period": "[dx, dy] per period in the fixed frame, approached by the run "
            "from the given start",
            "circle_centre": "for the run from the given start, fixed frame",
            "reversal_times": "sign changes of the per-period displacement along the mean "
            "direction",
            "motion_extent": "largest distance of P(nT) from the start up to t_end",
            "energy": "the hinge at the operating point: torque, work, power, cost of transport "
            "per period (docs/hinge.md)",
        }
        if self.k is not None:
            sign = "< 0: the speed grows" if self.k < 0 else \
                "> 0: the speed falls" if self.k > 0 else "= 0: no gain"
            notes["k"] = (f"k = <B P> with P(0) = 1; v1 gains -k T per period, so k {sign} "
                          "(the printed (3.2) has +k/P: see docs/paper-notes.md)")
        if self.turn_times is not None and self.motion != "turning":
            notes["turn_times"] = f"no turns: the motion is {self.motion} (see reversal_times)"
        return notes


#: the keys of :meth:`AnalysisResult.to_dict`
RESULT_KEYS = tuple(AnalysisResult.__dataclass_fields__)

#: the dimension of each numeric entry of :class:`AnalysisResult` (its unit follows from the
#: scenario's unit system: :meth:`AnalysisResult.units`)
RESULT_DIMENSIONS: dict[str, str] = {
    "period": "time", "t_end": "time", "speed_gain_per_period": "speed",
    "mean_acceleration": "acceleration", "mean_G1": "angular_acceleration",
    "k": "acceleration",
    "turn_times": "time", "floquet_multiplier": "1", "v1_periodic_at_phase0": "speed",
    "v1_mean": "speed", "v1_min": "speed", "v1_max": "speed", "convergence_time": "time",
    "rotation_per_period": "angle", "translation_per_period": "length",
    "circle_radius": "length", "circle_centre": "length", "drift_per_period": "length",
    "reversal_times": "time", "motion_extent": "length",
    # the hinge's energy at the operating point (rollerracer.analysis.energy)
    "energy.duration": "time", "energy.work": "energy", "energy.dissipated": "energy",
    "energy.kinetic_energy_gain": "energy", "energy.energy_balance_error": "energy",
    "energy.positive_work": "energy", "energy.mean_power": "power",
    "energy.mean_positive_power": "power", "energy.peak_torque": "torque",
    "energy.rms_torque": "torque", "energy.mean_v1": "speed", "energy.skid_dissipated": "energy",
    "energy.distance": "length", "energy.cost_of_transport": "energy_per_length",
    "energy.positive_cost_of_transport": "energy_per_length", "energy.v1_start": "speed",
}  # fmt: skip


def _unit_system(physical: PhysicalParams | None) -> str:
    """SI for a physical racer (not a formal realisation), else the paper's dimensionless."""
    return "SI" if physical is not None and not physical.formal else "dimensionless"


def result_units(system: str) -> dict[str, str]:
    """The unit of every numeric entry of an analysis in the unit ``system``."""
    return {key: unit(dimension, system) for key, dimension in RESULT_DIMENSIONS.items()}


def analyze(params: Scenario | ReducedParams | PhysicalParams, control: Control = None,
            t_end: float | None = None, *, v1_0: float = 0.0, psi_0: float = 0.0,
            x_0: float = 0.0, y_0: float = 0.0, max_periods: int = MAX_PERIODS,
            max_work: int = DEFAULT_MAX_WORK, floor=None,
            floor_periods: int = 300) -> AnalysisResult:
    """The asymptotic theory of the problem (see :class:`AnalysisResult`).

    ``analyze(scenario)`` takes the vehicle, control, initial state, horizon and floor from a
    :class:`~rollerracer.scenario.Scenario` (its horizon must start at t0 = 0: the theory
    counts periods from the control's phase 0); ``analyze(params, control, t_end, ...)`` is
    the older form. The numbers are in the scenario's units (:func:`result_units`).

    ``floor`` (a :class:`~rollerracer.friction.Coulomb` law; needs ``PhysicalParams``) puts
    the hinge's ``energy`` at the terminal speed on that floor, from ``floor_periods``
    periods of the stick/slip motion (:func:`.energy.floor_energy`); the rest is unchanged.

    Every stage is bounded before it starts: the period map by its Chebyshev degree budget,
    the per-period displacements up to t_end (no friction) and the transient followed to the
    circle's centre (friction) by ``max_periods`` periods and ``max_work`` work units of their
    quadratures (as the periodic engine's options of the same names).

    Raises:
        InvalidParameterError: bad t_end or initial values.
        SingularControlError: the control is not admissible.
        IntegrationError: a stage would exceed its budget.
    """
    if isinstance(params, Scenario):
        scenario = params
        if control is not None or t_end is not None:
            raise InvalidParameterError(
                "analyze(scenario) takes the control and t_end from the scenario; got also "
                + ", ".join(k for k, v in (("control", control), ("t_end", t_end)) if v is not None)
            )
        if scenario.t0:
            raise InvalidParameterError(
                f"analyze needs a horizon from t0 = 0 (the theory counts periods from the "
                f"control's phase 0), got t0 = {scenario.t0!r}"
            )
        state = scenario.state
        result = analyze(scenario.vehicle, scenario.control, scenario.t_end, v1_0=state.v1,
                         psi_0=state.psi, x_0=state.x, y_0=state.y, max_periods=max_periods,
                         max_work=max_work, floor=scenario.floor,
                         floor_periods=floor_periods)  # fmt: skip
        return dataclasses.replace(result, unit_system=scenario.units)
    if control is None or t_end is None:
        raise InvalidParameterError("analyze needs a Scenario, or params, control and t_end")
    max_periods = check_budget("max_periods", max_periods)
    max_work = check_budget("max_work", max_work)
    physical = params if isinstance(params, PhysicalParams) else None
    if physical is not None:
        params = params.reduced()
    if not isinstance(params, ReducedParams):
        raise InvalidParameterError(
            f"params must be ReducedParams or PhysicalParams, got {type(params).__name__}")
    values = {}
    for name, value in (("t_end", t_end), ("v1_0", v1_0), ("psi_0", psi_0), ("x_0", x_0),
                        ("y_0", y_0)):
        try:
            values[name] = float(value)
        except (TypeError, ValueError):
            raise InvalidParameterError(f"{name} must be a number, got {value!r}") from None
        if not math.isfinite(values[name]):
            raise InvalidParameterError(f"{name} must be finite, got {value!r}")
    if not values["t_end"] > 0:
        raise InvalidParameterError(f"t_end must be > 0, got {t_end!r}")
    t_end = values.pop("t_end")
    initial = values
    model = Model(params)
    pm = period_map(model, control)
    common = dict(period=pm.period, t_end=t_end, initial=initial, params=params.as_dict(),
                  control=control.as_dict())  # fmt: skip
    floor_result = None
    if floor is not None:
        floor_result = floor_energy(physical if physical is not None else params, control,
                                    floor, periods=floor_periods, v1_0=initial["v1_0"])
    if not params.has_friction:
        fa = frictionless(model, control, pm=pm)
        n_periods = int(math.floor(t_end / pm.period + 1e-12))
        D = period_displacements(pm, n_periods, initial["v1_0"], initial["psi_0"],
                                 max_periods=max_periods, max_work=max_work) \
            if pm.forcing_gain != 0.0 else np.zeros(0, complex)
        z = complex(initial["x_0"], initial["y_0"]) + np.concatenate([[0.0], np.cumsum(D)])
        reversals = turn_times_from_positions(z, pm.period) if D.size >= 2 else np.zeros(0)
        motion, basis = classify_period_starts(z)
        turns = reversals if motion == "turning" else ()
        return AnalysisResult(
            unit_system=_unit_system(physical),
            regime="frictionless",
            energy=floor_result or attractor_energy(
                params, control, v1_0=initial["v1_0"], speed_gain=fa.speed_gain_per_period),
            speed_gain_per_period=fa.speed_gain_per_period,
            mean_acceleration=fa.mean_acceleration,
            mean_G1=fa.mean_G1,
            omega_class=fa.omega_class,
            k=fa.k,
            turn_times=tuple(float(t) for t in turns),
            reversal_times=tuple(float(t) for t in reversals),
            motion=motion,
            motion_basis=basis,
            motion_extent=float(np.max(np.abs(z - z[0]))),
            **common,
        )
    va = viscous(model, control, pm=pm)
    motion = periodic_motion(va, max_work=max_work)
    centre = asymptotic_circle_centre(va, **initial, max_periods=max_periods,
                                      max_work=max_work)
    if motion.straight:
        kind = "directed"
        basis = (f"on the attractor each period turns the heading by "
                 f"{motion.rotation:.3g} = 0 mod 2 pi: a straight drift of "
                 f"{motion.drift_per_period:.6g} per period")  # fmt: skip
        drift = _limit_heading(va, initial["v1_0"], initial["psi_0"]) * complex(
            *motion.translation)
    else:
        kind = "bounded"
        basis = (f"on the attractor each period turns the heading by {motion.rotation:.6g} "
                 f"rad: the period starts lie on a circle of radius {motion.radius:.6g}")
        drift = 0j
    return AnalysisResult(
        unit_system=_unit_system(physical),
        regime="viscous",
        energy=floor_result or attractor_energy(params, control, va),
        floquet_multiplier=va.floquet_multiplier,
        v1_periodic_at_phase0=va.v1_periodic_at_phase0,
        v1_mean=va.v1_mean,
        v1_min=va.v1_min,
        v1_max=va.v1_max,
        convergence_time=va.convergence_time(initial["v1_0"], CONVERGENCE_TOL),
        rotation_per_period=motion.rotation,
        translation_per_period=motion.translation,
        circle_radius=motion.radius,
        circle_centre=centre,
        drift_per_period=(drift.real, drift.imag),
        motion=kind,
        motion_basis=basis,
        **common,
    )


def _limit_heading(va, v1_0: float, psi_0: float) -> complex:
    """exp(i psi_inf): the heading at phase 0 that a straight drift approaches.

    psi(nT) = psi_0 + n dpsi + K1(T) (v1_0 - Q0) (1 - mu^n) / (1 - mu), since
    v1(mT) - Q0 = mu^m (v1_0 - Q0); with dpsi = 0 mod 2 pi the limit is the last two terms.
    """
    pm = va.period_map
    T = pm.period
    one_minus_mu = -math.expm1(pm.log_multiplier)  # 1 - mu without cancellation
    if not one_minus_mu > 0:
        raise InvalidParameterError(
            f"the friction is too weak for a limit heading: the Floquet multiplier is 1 - "
            f"{one_minus_mu:.3g} (k1 = {pm.model.params.k1!r}, k2 = {pm.model.params.k2!r})")
    heading = psi_0 + float(pm.K1(T)) * (v1_0 - va.v1_periodic_at_phase0) / one_minus_mu
    return cmath.exp(1j * heading)


def classify_period_starts(z: np.ndarray) -> tuple[str, str]:
    """The kind of motion of the period-start points z_n and the numbers behind it.

    See the module docstring for the rule; returns (motion, one line on its basis).
    """
    D = np.diff(np.asarray(z, dtype=complex))
    if D.size == 0 or not np.any(D):
        return "directed", "no complete period with a displacement: nothing to classify"
    p = (D * np.exp(-1j * motion_axis(D))).real
    signs = np.signbit(p)
    cuts = np.flatnonzero(signs[:-1] != signs[1:]) + 1
    n = D.size
    if cuts.size == 0:
        return "directed", f"no reversal of the mean direction over {n} periods"
    bounds = np.concatenate([[0], cuts, [n]])
    legs = np.diff(bounds)
    median = float(np.median(legs))
    arcs = np.add.reduceat(np.abs(D), bounds[:-1])
    chords = np.abs(z[bounds[1:]] - z[bounds[:-1]])
    straight = float(np.median(np.divide(chords, arcs, out=np.ones_like(arcs), where=arcs > 0)))
    length = float(np.sum(np.abs(D)))
    headway = abs(complex(z[-1] - z[0])) / length
    counts = (f"{cuts.size} reversal(s) of the mean direction over {n} periods, median leg "
              f"{median:g} period(s), chord/length {straight:.3g}")  # fmt: skip
    if median >= MIN_LEG_PERIODS and straight >= STRAIGHT_LEG:
        return "turning", f"{counts}: long straight legs, the reversals are turns"
    if headway < DRIFT_FRACTION:
        return "bounded", (f"{counts}: loops, not turns; headway {headway:.3g} of the "
                           f"distance between period starts ({length:.6g})")
    return "directed", (f"{counts}: loops with headway {headway:.3g} of the distance "
                        f"between period starts ({length:.6g})")


def motion_of_trajectory(traj) -> tuple[str, str]:
    """:func:`classify_period_starts` of a computed run: P at t = nT, interpolated linearly
    between the samples (exact when they include the period starts)."""
    T = float(traj.control.period)
    t = np.asarray(traj.t)
    n = int(math.floor((t[-1] - t[0]) / T + 1e-9))
    starts = t[0] + np.arange(n + 1) * T
    return classify_period_starts(np.interp(starts, t, traj.x) + 1j * np.interp(starts, t, traj.y))
