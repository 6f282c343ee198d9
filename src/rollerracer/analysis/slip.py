"""Where rolling without slipping fails: the first time a wheel pair needs more than mu N.

The paper's remark (section 1): as the racer speeds up, the constraint reactions grow without
bound, so from some instant on the wheels cannot roll without slipping.  With a Coulomb
coefficient mu and normal loads N1, N2 on the two wheel pairs, pair i keeps rolling while the
horizontal force the ground must supply stays within mu N_i.  This module finds the first time
that fails.

What is compared with mu N_i.  By default only the lateral reaction |lambda_i| (the multiplier
of (2.3) with the constraints normalised as in (2.4): lambda1 n1 on pair 1, -lambda2 n2 on
pair 2) -- this is the paper's remark, which speaks of the reactions of the constraints.  With
viscous friction the ground also pushes each pair along its wheels: the two contacts of pair i
carry -k_i (u_i -+ b_i omega_i) tau_i, together -2 k_i u_i tau_i, with u1 = v1 and
u2 = v1 cos phi + v2 sin phi the velocities of C1, C2 along the wheels.  With
``include_rolling_friction=True`` the check uses the magnitude of the total horizontal force
on the pair, sqrt(lambda_i^2 + (2 k_i u_i)^2).  The check is per pair (the load and the force
of a pair, not of each wheel).

How the time is found.  The force is evaluated at the samples of the run; in the first
interval (t_{j-1}, t_j] where it exceeds mu N_i, the reduced equation (2.6) is integrated again
from the sample t_{j-1} with dense output and the crossing is located by Brent's method.  An
excursion above mu N_i that starts and ends between two samples is not seen: sample densely
(:func:`slip_onset` uses at least 256 samples per period of the control).

How close a run comes to slipping.  :func:`slip_report` gives, besides the onset, the
*margin* max_t max_i F_i(t) / (mu N_i) over the run (above 1 exactly when the samples show a
slip), the friction coefficient *needed* never to slip over the run, max_t max_i F_i / N_i
(= margin * mu), and -- with viscous friction, where every run approaches the periodic
solution Q of Proposition 2 -- the coefficient needed on the attractor for ever,
max_i max_{s in [0, T)} F_i(s) / N_i along Q (one period suffices: the motion on the attractor
repeats with period T).  Without friction the speed, and with it the reactions, grow without
bound, so no coefficient suffices for ever (None).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from ..control import Control
from ..engines.skidding import normal_loads as loads_of_floor
from ..errors import InvalidParameterError
from ..hinge_control import is_torque_control
from ..model import Model, kinematics
from ..params import PhysicalParams, ReducedParams
from ..scenario import Scenario
from ..simulation import MAX_SAMPLES, simulate
from ..trajectory import Trajectory
from .viscous import viscous

__all__ = [
    "SlipOnset",
    "SlipReport",
    "slip_onset",
    "slip_onset_in_trajectory",
    "slip_report",
    "slip_report_of_trajectory",
    "floor_of_scenario",
    "attractor_mu_needed",
    "contact_forces",
]

#: samples per period of the control used by :func:`slip_onset` (at least)
SAMPLES_PER_PERIOD = 256
#: samples of one period of the attractor scanned before the maximum is refined
ATTRACTOR_SAMPLES = 2048


@dataclass(frozen=True)
class SlipOnset:
    """The first instant a wheel pair would need more than mu N to keep rolling.

    Attributes:
        t: the onset time (where the force first reaches mu N_i).
        pair: 1 or 2, the pair that slips first (1 when both start at the same instant).
        force: the force compared with mu N_i there (|lambda_i|, or the total horizontal force
            with ``include_rolling_friction``), equal to ``limit`` up to the root tolerance
            (larger when the run starts beyond the limit, t = 0).
        limit: mu N_i.
        lambda1, lambda2, v1: the multipliers and the velocity at ``t``.
        mu, normal_loads, include_rolling_friction: the inputs of the check.
    """

    t: float
    pair: int
    force: float
    limit: float
    lambda1: float
    lambda2: float
    v1: float
    mu: float
    normal_loads: tuple[float, float]
    include_rolling_friction: bool

    def as_dict(self) -> dict[str, Any]:
        """The fields as a JSON-ready dict."""
        data = asdict(self)
        data["normal_loads"] = list(self.normal_loads)
        return data


@dataclass(frozen=True)
class SlipReport:
    """How a run stands against rolling without slipping: the onset and the margins.

    Attributes:
        onset: the first slip over the run (:class:`SlipOnset`), or None.
        margin: max over the samples and both pairs of F_i / (mu N_i); > 1 means a slip.
        margin_pair, margin_time: the pair and the sample time of that maximum.
        mu_needed: max over the samples of F_i / N_i: the smallest mu with no slip over the
            run (= margin * mu).
        mu_needed_attractor: with viscous friction, max over one period of the periodic
            solution Q of F_i / N_i: the smallest mu that keeps the racer rolling on the
            attractor for ever; None without friction (the reactions grow without bound).
        t_end: the end of the run.
        mu, normal_loads, include_rolling_friction: the inputs of the check.
    """

    onset: SlipOnset | None
    margin: float
    margin_pair: int
    margin_time: float
    mu_needed: float
    mu_needed_attractor: float | None
    t_end: float
    mu: float
    normal_loads: tuple[float, float]
    include_rolling_friction: bool

    def as_dict(self) -> dict[str, Any]:
        """The fields as a JSON-ready dict (``onset`` as a dict or None)."""
        data = asdict(self)
        data["onset"] = None if self.onset is None else self.onset.as_dict()
        data["normal_loads"] = list(self.normal_loads)
        return data


def _check_inputs(mu: Any, normal_loads: Any) -> tuple[float, tuple[float, float]]:
    try:
        mu_value = float(mu)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"mu must be a number, got {mu!r}") from None
    if not math.isfinite(mu_value) or not mu_value > 0:
        raise InvalidParameterError(f"mu must be a finite number > 0, got {mu!r}")
    if isinstance(normal_loads, str | bytes) or not hasattr(normal_loads, "__len__"):
        raise InvalidParameterError(
            f"normal_loads must be two numbers (N1, N2), got {normal_loads!r}"
        )
    if len(normal_loads) != 2:
        raise InvalidParameterError(
            f"normal_loads must be two numbers (N1, N2), got {len(normal_loads)}: "
            f"{list(normal_loads)!r}"
        )
    loads = []
    for i, value in enumerate(normal_loads, start=1):
        try:
            load = float(value)
        except (TypeError, ValueError):
            raise InvalidParameterError(f"N{i} must be a number, got {value!r}") from None
        if not math.isfinite(load) or load <= 0:
            raise InvalidParameterError(
                f"N{i} must be a finite number > 0 (a wheel pair without load cannot roll "
                f"without slipping), got {value!r}"
            )
        loads.append(load)
    return mu_value, (loads[0], loads[1])


def contact_forces(
    model: Model,
    phi: np.ndarray,
    dphi: np.ndarray,
    ddphi: np.ndarray,
    v1: np.ndarray,
    *,
    include_rolling_friction: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """The horizontal force on each wheel pair that the check compares with mu N_i.

    |lambda_i| by default; sqrt(lambda_i^2 + (2 k_i u_i)^2) with ``include_rolling_friction``
    (see the module docstring).
    """
    lambda1, lambda2 = model.multipliers(phi, dphi, ddphi, v1)
    force1, force2 = np.abs(lambda1), np.abs(lambda2)
    if include_rolling_friction:
        p = model.params
        v2 = model.v2(phi, dphi, v1)
        u1 = np.asarray(v1, dtype=float)
        u2 = kinematics.u2(phi, v1, v2)
        force1 = np.hypot(lambda1, 2.0 * p.k1 * u1)
        force2 = np.hypot(lambda2, 2.0 * p.k2 * u2)
    return force1, force2


def _first_crossing(model, control, t, v1, excess, j, rtol, atol, rolling, limit, pair):
    """The time in (t[j-1], t[j]] where the excess of ``pair`` first becomes positive."""
    t0, t1 = float(t[j - 1]), float(t[j])
    solution = solve_ivp(
        lambda s, y: [float(model.dv1(control.phi(s), control.dphi(s), control.ddphi(s), y[0]))],
        (t0, t1),
        [float(v1[j - 1])],
        method="DOP853",
        rtol=rtol,
        atol=atol,
        dense_output=True,
    )

    def g(s: float) -> float:
        v = solution.sol(s)[0]
        forces = contact_forces(
            model, control.phi(s), control.dphi(s), control.ddphi(s), v,
            include_rolling_friction=rolling,
        )  # fmt: skip
        return float(forces[pair - 1]) - limit

    g0, g1 = g(t0), g(t1)
    if solution.success and g0 <= 0 < g1:
        return brentq(g, t0, t1, xtol=1e-14 * max(1.0, abs(t1)), rtol=4 * np.finfo(float).eps)
    # the re-integration disagrees with the samples in the last digits: interpolate linearly
    e0, e1 = excess[j - 1], excess[j]
    return t0 + (t1 - t0) * (-e0) / (e1 - e0) if e1 != e0 else t1


def slip_onset_in_trajectory(
    traj: Trajectory,
    mu: float,
    normal_loads: Sequence[float],
    *,
    include_rolling_friction: bool = False,
    refine: bool = True,
) -> SlipOnset | None:
    """The first time in ``traj`` a wheel pair needs more than mu N_i, or None.

    ``refine=False`` interpolates linearly between the samples instead of integrating again.

    Raises:
        InvalidParameterError: mu <= 0, a negative load, a non-finite value or not two loads.
    """
    mu, loads = _check_inputs(mu, normal_loads)
    model = Model(traj.params)
    control = traj.control
    t, phi, dphi, v1 = traj.t, traj.phi, traj.dphi, traj.v1
    ddphi = np.asarray(control.ddphi(t), dtype=float)
    forces = contact_forces(
        model, phi, dphi, ddphi, v1, include_rolling_friction=include_rolling_friction
    )
    candidates = []
    for pair, (force, load) in enumerate(zip(forces, loads, strict=True), start=1):
        limit = mu * load
        excess = force - limit
        above = np.flatnonzero(excess > 0)
        if above.size == 0:
            continue
        j = int(above[0])
        if j == 0:
            onset = float(t[0])
        elif refine:
            onset = _first_crossing(
                model, control, t, v1, excess, j, traj.rtol, traj.atol,
                include_rolling_friction, limit, pair,
            )  # fmt: skip
        else:
            e0, e1 = excess[j - 1], excess[j]
            onset = float(t[j - 1] + (t[j] - t[j - 1]) * (-e0) / (e1 - e0))
        candidates.append((onset, pair, j, limit))
    if not candidates:
        return None
    onset, pair, j, limit = min(candidates)
    # state at the onset: v1 by re-integration from the sample before (exact at a sample)
    if onset == t[j]:
        v = float(v1[j])
    elif j == 0:
        v = float(v1[0])
    else:
        solution = solve_ivp(
            lambda s, y: [
                float(model.dv1(control.phi(s), control.dphi(s), control.ddphi(s), y[0]))
            ],
            (float(t[j - 1]), onset),
            [float(v1[j - 1])],
            method="DOP853",
            rtol=traj.rtol,
            atol=traj.atol,
        )
        v = float(solution.y[0, -1])
    at = (control.phi(onset), control.dphi(onset), control.ddphi(onset), v)
    lambda1, lambda2 = model.multipliers(*at)
    force = contact_forces(model, *at, include_rolling_friction=include_rolling_friction)
    return SlipOnset(
        t=float(onset),
        pair=pair,
        force=float(force[pair - 1]),
        limit=limit,
        lambda1=float(lambda1),
        lambda2=float(lambda2),
        v1=v,
        mu=mu,
        normal_loads=loads,
        include_rolling_friction=include_rolling_friction,
    )


def floor_of_scenario(scenario: Scenario) -> tuple[float, tuple[float, float]]:
    """(mu, (N1, N2)) of the scenario's floor: its loads, or the static split of the weight.

    Raises:
        InvalidParameterError: a scenario without a floor, or loads from gravity without
            physical parameters.
    """
    if scenario.floor is None:
        raise InvalidParameterError(
            f"the slip check needs a floor, and the scenario {scenario.label!r} has none: give "
            "it one (scenario.replace(floor=Coulomb(mu, gravity=9.81)); rollerracer slip --mu)"
        )
    return scenario.floor.mu, loads_of_floor(scenario.floor, scenario.physical)


def _scenario_run(scenario: Scenario, samples: int | None, rtol: float,
                  atol: float) -> Trajectory:  # fmt: skip
    """The rolling run of a scenario scanned for slip (its floor set aside: the check asks
    whether the ideal run would slip)."""
    if is_torque_control(scenario.control):
        _refuse_torque(scenario.control)
    samples = _scan_samples(scenario.t_end - scenario.t0, scenario.control, samples)
    return simulate(scenario.replace(floor=None), samples=samples, rtol=rtol, atol=atol)


def slip_onset(
    params: Scenario | ReducedParams | PhysicalParams,
    control: Control | None = None,
    t_end: float | None = None,
    mu: float | None = None,
    normal_loads: Sequence[float] | None = None,
    *,
    include_rolling_friction: bool = False,
    v1_0: float = 0.0,
    psi_0: float = 0.0,
    x_0: float = 0.0,
    y_0: float = 0.0,
    samples: int | None = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> SlipOnset | None:
    """Simulate from t = 0 to ``t_end`` and return the first slip, or None if none before.

    The problem is a :class:`~rollerracer.scenario.Scenario` (its floor gives mu and the
    loads, its horizon and state the run), or, as older scripts write it, ``params, control,
    t_end, mu, normal_loads`` with the initial keywords.  ``samples`` defaults to
    max(2001, 256 per period of the control); see :func:`slip_onset_in_trajectory` for the
    rest.

    Raises:
        InvalidParameterError: bad mu or loads (checked before simulating), or a bad run.
    """
    traj, mu, normal_loads = _problem_run(params, control, t_end, mu, normal_loads,
                                          (v1_0, psi_0, x_0, y_0), samples, rtol, atol)
    return slip_onset_in_trajectory(
        traj, mu, normal_loads, include_rolling_friction=include_rolling_friction
    )


def _problem_run(params, control, t_end, mu, normal_loads, start, samples, rtol, atol):
    """(run, mu, loads) of either form of :func:`slip_onset` / :func:`slip_report`."""
    if isinstance(params, Scenario):
        given = [name for name, value in (("control", control), ("t_end", t_end), ("mu", mu),
                                          ("normal_loads", normal_loads)) if value is not None]
        if given or any(start):
            raise InvalidParameterError(
                "the slip check of a scenario takes the problem and the floor from it; got "
                f"also {', '.join(given) or 'an initial state'}: change the scenario instead "
                "(scenario.replace(floor=Coulomb(...)), scenario.with_overrides({...}))"
            )
        mu, normal_loads = floor_of_scenario(params)
        _check_inputs(mu, normal_loads)
        return _scenario_run(params, samples, rtol, atol), mu, normal_loads
    _check_inputs(mu, normal_loads)
    return _run(params, control, t_end, *start, samples, rtol, atol), mu, normal_loads


def _run(params, control, t_end, v1_0, psi_0, x_0, y_0, samples, rtol, atol) -> Trajectory:
    """The run scanned for slip: max(2001, 256 samples per period) unless ``samples``."""
    if is_torque_control(control):
        _refuse_torque(control)
    samples = _scan_samples(t_end, control, samples)
    return simulate(
        params, control, t_end, v1_0=v1_0, psi_0=psi_0, x_0=x_0, y_0=y_0,
        rtol=rtol, atol=atol, samples=samples,
    )  # fmt: skip


def _refuse_torque(control) -> None:
    raise InvalidParameterError(
        f"the slip onset is computed for a prescribed hinge angle, got the torque control "
        f"{control!r}; for a torque-driven hinge run simulate(..., friction=Coulomb(...)) "
        "(rollerracer simulate --mu): its first slip is in the run's info"
    )


def _scan_samples(t_end, control, samples: int | None) -> int | None:
    """The samples of the slip scan: ``samples``, else max(2001, 256 per period)."""
    if samples is None:
        try:
            periods = float(t_end) / control.period
        except (TypeError, ValueError):
            periods = 0.0
        periods = periods if math.isfinite(periods) else 0.0
        wanted = SAMPLES_PER_PERIOD * max(periods, 0.0)
        if wanted > MAX_SAMPLES:  # simulate's budget: say what the horizon asks for
            raise InvalidParameterError(
                f"t_end = {float(t_end):g} is {periods:.6g} periods of the control, and the "
                f"slip scan takes {SAMPLES_PER_PERIOD} samples a period: {wanted:.3g} samples, "
                f"more than simulate's {MAX_SAMPLES}; give a shorter t_end or fewer samples "
                "(samples=..., rollerracer slip --samples N)")
        samples = max(2001, int(math.ceil(wanted)) + 1)
    return samples


def _ratios(forces, loads):
    """F_i / N_i for both pairs, stacked as an array of shape (2, n)."""
    return np.stack([np.asarray(f, dtype=float) / n for f, n in zip(forces, loads, strict=True)])


def attractor_mu_needed(
    params: ReducedParams | PhysicalParams,
    control: Control,
    normal_loads: Sequence[float],
    *,
    include_rolling_friction: bool = False,
) -> float | None:
    """max_i max_s F_i(s) / N_i along the periodic solution Q (viscous friction), else None.

    One period of Q is scanned on :data:`ATTRACTOR_SAMPLES` points and the largest value
    refined by a bounded scalar maximisation around the best sample.

    Raises:
        InvalidParameterError: bad loads.
    """
    from scipy.optimize import minimize_scalar


    _, loads = _check_inputs(1.0, normal_loads)
    if isinstance(params, PhysicalParams):
        params = params.reduced()
    if not params.has_friction:
        return None
    model = Model(params)
    analysis = viscous(model, control)
    T = analysis.period

    def ratios(s):
        s = np.asarray(s, dtype=float)
        forces = contact_forces(
            model, control.phi(s), control.dphi(s), control.ddphi(s), analysis.Q(s),
            include_rolling_friction=include_rolling_friction,
        )  # fmt: skip
        return _ratios(forces, loads)

    s = np.linspace(0.0, T, ATTRACTOR_SAMPLES, endpoint=False)
    values = ratios(s)
    best = float(values.max())
    h = T / ATTRACTOR_SAMPLES
    for pair in (0, 1):
        j = int(np.argmax(values[pair]))
        found = minimize_scalar(
            lambda x, i=pair: -float(ratios(x % T)[i]), bounds=(s[j] - h, s[j] + h),
            method="bounded", options={"xatol": 1e-12 * T},
        )  # fmt: skip
        best = max(best, -float(found.fun))
    return best


def slip_report_of_trajectory(
    traj: Trajectory,
    mu: float,
    normal_loads: Sequence[float],
    *,
    include_rolling_friction: bool = False,
) -> SlipReport:
    """:class:`SlipReport` of a computed run (onset refined as in :func:`slip_onset_in_trajectory`).

    Raises:
        InvalidParameterError: bad mu or loads.
    """
    mu, loads = _check_inputs(mu, normal_loads)
    model = Model(traj.params)
    ddphi = np.asarray(traj.control.ddphi(traj.t), dtype=float)
    forces = contact_forces(
        model, traj.phi, traj.dphi, ddphi, traj.v1,
        include_rolling_friction=include_rolling_friction,
    )  # fmt: skip
    values = _ratios(forces, loads)
    pair, j = np.unravel_index(int(np.argmax(values)), values.shape)
    needed = float(values[pair, j])
    return SlipReport(
        onset=slip_onset_in_trajectory(
            traj, mu, loads, include_rolling_friction=include_rolling_friction
        ),
        margin=needed / mu,
        margin_pair=int(pair) + 1,
        margin_time=float(traj.t[j]),
        mu_needed=needed,
        mu_needed_attractor=attractor_mu_needed(
            traj.params, traj.control, loads, include_rolling_friction=include_rolling_friction
        ),
        t_end=float(traj.t[-1]),
        mu=mu,
        normal_loads=loads,
        include_rolling_friction=include_rolling_friction,
    )


def slip_report(
    params: Scenario | ReducedParams | PhysicalParams,
    control: Control | None = None,
    t_end: float | None = None,
    mu: float | None = None,
    normal_loads: Sequence[float] | None = None,
    *,
    include_rolling_friction: bool = False,
    v1_0: float = 0.0,
    psi_0: float = 0.0,
    x_0: float = 0.0,
    y_0: float = 0.0,
    samples: int | None = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> SlipReport:
    """Simulate as :func:`slip_onset` does (either of its forms: a scenario with a floor, or
    the older arguments) and return the onset with the margins.

    Raises:
        InvalidParameterError: bad mu or loads (checked before simulating), or a bad run.
    """
    traj, mu, normal_loads = _problem_run(params, control, t_end, mu, normal_loads,
                                          (v1_0, psi_0, x_0, y_0), samples, rtol, atol)
    return slip_report_of_trajectory(
        traj, mu, normal_loads, include_rolling_friction=include_rolling_friction
    )
