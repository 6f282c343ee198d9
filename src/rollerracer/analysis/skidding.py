"""After the slip onset: the continued stick/slip run, and what becomes of the speed-up.

:func:`continued_run` runs a problem twice over [0, t_end] through ``simulate(...,
engine="skidding")`` -- ideal (a floor whose friction cone is never left) and skidding
(Coulomb friction, :mod:`rollerracer.engines.skidding`) -- and reports the
onset, the fraction of the time each wheel pair slipped, the distance the hinge lost against the
ideal run and the energy that skidding dissipated.

:func:`speed_law` answers "how fast does this gait really get on this floor?".  Without
friction the ideal racer gains the same speed every period for ever (section 3 of the paper).
With Coulomb friction the lateral reactions the knife edges would need grow with the speed;
once they exceed mu N the pairs skid, and skidding only dissipates (its power is
-mu N_i |s_i| <= 0).  The function integrates many periods, strobes v1 at the period starts
t = kT and classifies the late motion:

* ``"terminal"``: the strobed speed settles (relative change per period below ``tol``): the
  run has reached a periodic stick/slip attractor; its terminal speed is the period mean of v1
  there, and the approach is fitted by v1(kT) = V - A exp(-k / tau);
* ``"growing"``: it still grows at the end; the late growth is fitted by a power law
  v1(kT) ~ C k^p (p = 1 is the ideal linear growth);
* ``"no slip"``: the pairs never slipped in the run (the ideal speed-up, linear in time).

:func:`terminal_speed_map` evaluates it over a grid of (mu, alpha) for a harmonic gait.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from .._validate import integer_at_least
from ..control import Control, Harmonic
from ..engines.skidding import SkidRun, normal_loads
from ..errors import InvalidParameterError
from ..friction import Coulomb
from ..params import PhysicalParams
from ..simulation import simulate
from ..trajectory import Trajectory

__all__ = [
    "ContinuedRun",
    "continued_run",
    "SpeedLaw",
    "speed_law",
    "speed_law_run",
    "terminal_speed_map",
    "KINDS",
]

#: the classes of :func:`speed_law`
KINDS = ("terminal", "growing", "no slip")
#: the floor of the ideal run: lateral forces up to 1e300 held, so the pairs never slip (the
#: hybrid run stays in its stick-stick mode, the paper's knife edges)
_NEVER_SLIPS = Coulomb(mu=1.0, normal_loads=(1e300, 1e300))
#: the events of the skidding engine that switch a pair's mode
_SWITCHES = ("skid_start", "skid_stop", "skid_reverse")


def _physical(params: Any) -> PhysicalParams:
    if not isinstance(params, PhysicalParams):
        raise InvalidParameterError(
            "skidding needs the masses, offsets and central moments of the platforms "
            "(PhysicalParams): once a pair slips the motion depends on more than the reduced "
            f"parameters; got {type(params).__name__} (the 'toy' preset has them)"
        )
    return params


def _limits(friction: Coulomb, physical: PhysicalParams) -> tuple[float, float]:
    if not isinstance(friction, Coulomb):
        raise InvalidParameterError(f"friction must be a Coulomb law, got {friction!r}")
    n1, n2 = normal_loads(friction, physical)
    return friction.mu * n1, friction.mu * n2


@dataclass(frozen=True)
class ContinuedRun:
    """The skidding run against the ideal one over [0, t_end].

    Attributes:
        t_end, mu, normal_loads: the problem.
        onset_t, onset_pair: the first stick -> slip switch (None when none).
        slip_fraction_1, slip_fraction_2, slip_fraction_any: fraction of [0, t_end] during
            which pair 1, pair 2, either pair slipped.
        distance_ideal, distance_skidding: path length of the hinge P.
        distance_lost: their difference.
        v1_ideal, v1_skidding: v1 at t_end.
        hinge_work_ideal, hinge_work_skidding: work of the hinge torque.
        skid_dissipation: energy dissipated by skidding; viscous_dissipation by the wheels.
        switches: number of mode switches; max_switches_per_period over complete periods.
    """

    t_end: float
    mu: float
    normal_loads: tuple[float, float]
    onset_t: float | None
    onset_pair: int | None
    slip_fraction_1: float
    slip_fraction_2: float
    slip_fraction_any: float
    distance_ideal: float
    distance_skidding: float
    distance_lost: float
    v1_ideal: float
    v1_skidding: float
    hinge_work_ideal: float
    hinge_work_skidding: float
    skid_dissipation: float
    viscous_dissipation: float
    switches: int
    max_switches_per_period: int

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready fields."""
        data = asdict(self)
        data["normal_loads"] = list(self.normal_loads)
        return data


def switch_times(run: Trajectory | SkidRun) -> np.ndarray:
    """The times of the mode switches of a skidding run (its events; not the pairs slipping
    from t = 0), or of the hybrid run of :mod:`rollerracer.engines.skidding`."""
    if isinstance(run, SkidRun):
        return np.array([s.t for s in run.switches])
    return np.array([e.t for e in run.events_of(*_SWITCHES) if not e.detail.get("initial")])


def segments(run: Trajectory) -> list[tuple[float, float, bool, bool]]:
    """(t_start, t_stop, pair 1 slips, pair 2 slips) of every mode interval of a skidding
    run, from its events (each gives the mode after it)."""
    out: list[tuple[float, float, bool, bool]] = []
    start, mode = 0.0, (False, False)
    for event in run.events_of(*_SWITCHES):
        if event.t > start:
            out.append((start, event.t, *mode))
        start, mode = event.t, (bool(event.detail["mode"][0]), bool(event.detail["mode"][1]))
    out.append((start, float(run.t[-1]), *mode))
    return out


def slip_time(run: Trajectory, start: float = 0.0) -> tuple[float, float, float]:
    """Time from ``start`` during which pair 1, pair 2, and either pair slipped (exact, from
    the events)."""
    totals = [0.0, 0.0, 0.0]
    for a, b, slip1, slip2 in segments(run):
        length = max(0.0, b - max(a, start))
        totals[0] += length * slip1
        totals[1] += length * slip2
        totals[2] += length * (slip1 or slip2)
    return totals[0], totals[1], totals[2]


def switches_per_period(run: Trajectory | SkidRun, period: float) -> np.ndarray:
    """Number of mode switches in each complete period of the run."""
    periods = int(math.floor(run.t[-1] / period + 1e-9))
    if periods == 0:
        return np.zeros(0, dtype=int)
    return np.histogram(switch_times(run), bins=periods, range=(0.0, periods * period))[0]


def _skidding_run(physical: PhysicalParams, control: Any, friction: Coulomb, t_end: float,
                  **options: Any) -> Trajectory:
    return simulate(physical, control, t_end, engine="skidding", friction=friction, **options)


def continued_run(
    params: PhysicalParams,
    control: Control,
    t_end: float,
    friction: Coulomb,
    *,
    v1_0: float = 0.0,
    psi_0: float = 0.0,
    x_0: float = 0.0,
    y_0: float = 0.0,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> ContinuedRun:
    """Skid over [0, t_end] and compare with the ideal run (see :class:`ContinuedRun`)."""
    physical = _physical(params)
    _limits(friction, physical)
    t_end = float(t_end)
    initial = dict(v1_0=v1_0, psi_0=psi_0, x_0=x_0, y_0=y_0, rtol=rtol, atol=atol,
                   t_eval=[0.0, t_end])
    skid = _skidding_run(physical, control, friction, t_end, **initial)
    ideal = _skidding_run(physical, control, _NEVER_SLIPS, t_end, **initial)
    # the first stick -> slip switch (a pair slipping from t = 0 has no switch)
    onset = [e for e in skid.events_of("skid_start") if not e.detail.get("initial")]
    slip1, slip2, either = slip_time(skid)
    per_period = switches_per_period(skid, control.period)
    switches = int(switch_times(skid).size)
    return ContinuedRun(
        t_end=t_end,
        mu=friction.mu,
        normal_loads=normal_loads(friction, physical),
        onset_t=onset[0].t if onset else None,
        onset_pair=int(onset[0].detail["pair"]) if onset else None,
        slip_fraction_1=slip1 / t_end,
        slip_fraction_2=slip2 / t_end,
        slip_fraction_any=either / t_end,
        distance_ideal=float(ideal["path_length"][-1]),
        distance_skidding=float(skid["path_length"][-1]),
        distance_lost=float(ideal["path_length"][-1] - skid["path_length"][-1]),
        v1_ideal=float(ideal.v1[-1]),
        v1_skidding=float(skid.v1[-1]),
        hinge_work_ideal=float(ideal["hinge_work"][-1]),
        hinge_work_skidding=float(skid["hinge_work"][-1]),
        skid_dissipation=float(skid["skid_dissipation"][-1]),
        viscous_dissipation=float(skid["viscous_dissipation"][-1]),
        switches=switches,
        max_switches_per_period=int(per_period.max()) if per_period.size else switches,
    )


@dataclass(frozen=True)
class SpeedLaw:
    """What becomes of the speed-up for one gait and one floor (see the module docstring).

    Attributes:
        kind: ``"terminal"``, ``"growing"`` or ``"no slip"``.
        periods: number of periods integrated.
        strobe: v1(kT), k = 0 ... periods (list).
        terminal_speed: period mean of v1 on the attractor (``"terminal"``), else None.
        path_speed: mean speed of the hinge along its path over the last period.
        relaxation_periods: tau of the fit v1(kT) = V - A exp(-k / tau) (``"terminal"``).
        growth_exponent, growth_coefficient: p and C of v1(kT) ~ C k^p over the last half
            (``"growing"`` and ``"no slip"``).
        last_change: |v1(NT) - v1((N-1)T)| / |v1(NT)|.
        slip_fraction_1, slip_fraction_2: fraction of the last period each pair slipped.
        switches_last_period: mode switches in the last period.
        mu, alpha: the friction coefficient, and the amplitude of a harmonic gait (else None).
    """

    kind: str
    periods: int
    strobe: list[float]
    terminal_speed: float | None
    path_speed: float
    relaxation_periods: float | None
    growth_exponent: float | None
    growth_coefficient: float | None
    last_change: float
    slip_fraction_1: float
    slip_fraction_2: float
    switches_last_period: int
    mu: float
    alpha: float | None

    def as_dict(self, strobe: bool = False) -> dict[str, Any]:
        """JSON-ready fields (the strobed speeds only with ``strobe=True``)."""
        data = asdict(self)
        if not strobe:
            del data["strobe"]
        return data


def _exponential_fit(strobe: np.ndarray, terminal: float) -> float | None:
    """tau (periods) of |v1(kT) - V| ~ A exp(-k / tau), fitted where the gap is resolved."""
    gap = np.abs(strobe - terminal)
    scale = max(abs(terminal), 1e-300)
    k = np.arange(strobe.size)
    peak = int(np.argmax(gap))
    use = (k >= peak) & (gap > 1e-7 * scale) & (gap < 0.5 * gap[peak])
    if np.count_nonzero(use) < 3:
        return None
    slope = np.polyfit(k[use], np.log(gap[use]), 1)[0]
    return float(-1.0 / slope) if slope < 0 else None


def speed_law(
    params: PhysicalParams,
    control: Any,
    friction: Coulomb,
    *,
    periods: int = 300,
    tol: float = 1e-6,
    rtol: float = 1e-9,
    atol: float = 1e-11,
    v1_0: float = 0.0,
    phi_0: float | None = None,
    dphi_0: float | None = None,
) -> SpeedLaw:
    """Integrate ``periods`` periods with skidding and classify the late speed (module doc).

    The same as ``speed_law_run(...)[0]`` (see :func:`speed_law_run`).
    """
    return speed_law_run(params, control, friction, periods=periods, tol=tol, rtol=rtol,
                         atol=atol, v1_0=v1_0, phi_0=phi_0, dphi_0=dphi_0)[0]  # fmt: skip


def speed_law_run(
    params: PhysicalParams,
    control: Any,
    friction: Coulomb,
    *,
    periods: int = 300,
    tol: float = 1e-6,
    rtol: float = 1e-9,
    atol: float = 1e-11,
    v1_0: float = 0.0,
    phi_0: float | None = None,
    dphi_0: float | None = None,
    samples_per_period: int = 64,
) -> tuple[SpeedLaw, SkidRun]:
    """:func:`speed_law` and the stick/slip run behind it, sampled at ``samples_per_period``
    points per period from t = 0 (the period starts t = kT are samples): what the hinge's
    energy at the terminal speed is read from (:mod:`rollerracer.analysis.energy`).

    ``tol`` is the relative change of the strobed speed per period below which the speed
    counts as settled (the integration error, about ``rtol`` per period, must stay below it).
    ``control`` is a prescribed gait or a hinge torque control (a servo, a periodic torque:
    the speed is strobed at the periods of the control; ``phi_0``, ``dphi_0`` start its hinge).

    Raises:
        InvalidParameterError: reduced-only parameters, or fewer than 10 periods.
    """
    physical = _physical(params)
    _limits(friction, physical)
    integer_at_least("periods", periods, 10)
    if (isinstance(samples_per_period, bool) or not isinstance(samples_per_period, int)
            or samples_per_period < 8):
        raise InvalidParameterError(
            f"samples_per_period must be an integer >= 8, got {samples_per_period!r}")
    T = control.period
    per = samples_per_period
    times = np.linspace(0.0, periods * T, periods * per + 1)
    run = _skidding_run(physical, control, friction, periods * T, t_eval=times, v1_0=v1_0,
                        phi_0=phi_0, dphi_0=dphi_0, rtol=rtol, atol=atol)  # fmt: skip
    strobe = run.v1[::per]
    last = slice((periods - 1) * per, periods * per + 1)
    t_last, v_last = run.t[last], run.v1[last]
    mean_v1 = float(np.trapezoid(v_last, t_last) / T)
    path = run["path_length"]
    path_speed = float((path[-1] - path[-1 - per]) / T)
    last_change = float(abs(strobe[-1] - strobe[-2]) / max(abs(strobe[-1]), 1e-300))
    start_last = (periods - 1) * T
    slip1, slip2, _ = slip_time(run, start_last)
    switch_t = switch_times(run)
    switches_last = int(np.count_nonzero(switch_t >= start_last))
    kind = "no slip" if not run.events_of(*_SWITCHES) else (
        "terminal" if last_change < tol else "growing"
    )
    terminal = mean_v1 if kind == "terminal" else None
    relaxation = _exponential_fit(strobe, float(strobe[-1])) if kind == "terminal" else None
    exponent = coefficient = None
    if kind != "terminal":
        k = np.arange(strobe.size)
        late = (k >= periods // 2) & (np.abs(strobe) > 0)
        p, logc = np.polyfit(np.log(k[late]), np.log(np.abs(strobe[late])), 1)
        exponent, coefficient = float(p), float(math.exp(logc))
    law = SpeedLaw(
        kind=kind,
        periods=periods,
        strobe=[float(v) for v in strobe],
        terminal_speed=terminal,
        path_speed=path_speed,
        relaxation_periods=relaxation,
        growth_exponent=exponent,
        growth_coefficient=coefficient,
        last_change=last_change,
        slip_fraction_1=slip1 / T,
        slip_fraction_2=slip2 / T,
        switches_last_period=switches_last,
        mu=friction.mu,
        alpha=control.alpha if isinstance(control, Harmonic) else None,
    )
    return law, run


def terminal_speed_map(
    params: PhysicalParams,
    Omega: float,
    mus: Any,
    alphas: Any,
    *,
    gravity: float = 9.81,
    periods: int = 300,
    beta: float = 0.0,
) -> dict[str, Any]:
    """:func:`speed_law` over the grid mus x alphas of a harmonic gait (loads from gravity).

    Returns ``{"mu": [...], "alpha": [...], "terminal_speed": [[...]], "kind": [[...]],
    "path_speed": [[...]], "slip_fraction": [[...]]}`` with rows over mu and columns over
    alpha; terminal_speed is NaN where the speed did not settle within ``periods``.
    """
    mus = [float(m) for m in np.atleast_1d(mus)]
    alphas = [float(a) for a in np.atleast_1d(alphas)]
    speeds, kinds, path, slip = [], [], [], []
    for mu in mus:
        row_v, row_k, row_p, row_s = [], [], [], []
        for alpha in alphas:
            law = speed_law(
                params, Harmonic(alpha=alpha, Omega=Omega, beta=beta),
                Coulomb(mu, gravity=gravity), periods=periods,
            )  # fmt: skip
            row_v.append(law.terminal_speed if law.terminal_speed is not None else math.nan)
            row_k.append(law.kind)
            row_p.append(law.path_speed)
            row_s.append(max(law.slip_fraction_1, law.slip_fraction_2))
        speeds.append(row_v)
        kinds.append(row_k)
        path.append(row_p)
        slip.append(row_s)
    return {"mu": mus, "alpha": alphas, "Omega": float(Omega), "terminal_speed": speeds,
            "kind": kinds, "path_speed": path, "slip_fraction": slip}  # fmt: skip
