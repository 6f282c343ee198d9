"""The planner of ``rollerracer plan``: a hinge motion from a start pose to a target pose.

A plan is a :class:`~rollerracer.controls.Schedule` of three kinds of segments, joined by the
schedule's C² blends (one gait period long):

1. a harmonic gait alpha1 sin(Omega t) + beta1 for n1 whole periods (speed up, turn),
2. optionally a second one, alpha2, beta2 for n2 periods (a second turn, for a heading),
3. a coast: the hinge held at b3 (a :class:`~rollerracer.controls.Hold`), the racer rolling
   on a circle; with ``rest`` until the speed has decayed below a quarter of the rest bound,
   else for a duration d3 after which the plan ends.

The method (docs/planning.md): a **search** over (alpha, beta1, n1[, beta2, n2], b3[, d3])
on grids, each candidate evaluated by composing the exact one-period maps of the gaits and the
closed-form coast (:mod:`~rollerracer.planning.primitives`; blends neglected), then a
**shooting refinement** of the continuous parameters (alpha_k, beta_k, b3, d3; the periods
stay whole, so consecutive gaits meet at the same phase) by damped Gauss-Newton on the full
model: each evaluation is :func:`rollerracer.simulate` of the candidate schedule up to the end
of the coast's blend, from where the coast is the exact closed form. The **replay** of the
final schedule by :func:`rollerracer.simulate` (the whole horizon, the default engine) decides:
its end pose, end speed and the hinge's limits on its samples are what the plan reports.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .._validate import finite_float, positive
from ..controls import Harmonic, Hold, Schedule, Segment
from ..errors import InvalidParameterError, PlanError, RollerRacerError
from ..model.model import Model
from ..scenario import Scenario
from ..simulation import MAX_SAMPLES, simulate
from ..state import State
from ..trajectory import Trajectory
from .primitives import coast, coast_decay, gait_primitive

__all__ = ["Target", "Limits", "Plan", "plan", "REST_FRACTION", "POSITION_TOL", "HEADING_TOL"]

#: the default tolerances of a plan: 0.1 body length and 5 degrees
POSITION_TOL = 0.1
HEADING_TOL = math.radians(5.0)
#: "at rest": below this many body lengths per second
REST_SPEED = 0.05
#: the coast of a rest plan ends at this fraction of the rest speed (margin for the replay)
REST_FRACTION = 0.25
#: grids of the search
_BETAS = 9
_COAST_ANGLES = 13
_MAX_PERIODS_1 = 14
_MAX_PERIODS_2 = 8
_COAST_TIMES = 80
#: samples per gait period of the replay (the limits are checked on them)
_SAMPLES_PER_PERIOD = 40
#: the solver of the refinement's runs (its error, ~1e-6 of the path, is far below the
#: tolerances; the replay runs at simulate's defaults)
_REFINE_OPTIONS = {"engine": "ode", "method": "RK45", "rtol": 1e-6, "atol": 1e-8}
#: refinement: Gauss-Newton iterations per candidate, candidates refined at most
_ITERATIONS = 12
_CANDIDATES = 4


@dataclass(frozen=True)
class Target:
    """The target pose: the hinge P at (x, y), and the heading psi if given (radians)."""

    x: float
    y: float
    psi: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", finite_float("target x", self.x))
        object.__setattr__(self, "y", finite_float("target y", self.y))
        if self.psi is not None:
            object.__setattr__(self, "psi", finite_float("target psi", self.psi))


@dataclass(frozen=True)
class Limits:
    """The hinge's limits: |phi| <= phi_max (rad), |phi'| <= dphi_max (rad per time unit),
    and, if given, the hinge torque |tau| <= max_torque (the servo's limit; physical racers)."""

    phi_max: float = 0.8
    dphi_max: float = 5.0
    max_torque: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "phi_max", positive("phi_max", self.phi_max))
        if self.phi_max >= math.pi / 2:
            raise InvalidParameterError(f"phi_max must be < pi/2, got {self.phi_max!r}")
        object.__setattr__(self, "dphi_max", positive("dphi_max", self.dphi_max))
        if self.max_torque is not None:
            object.__setattr__(self, "max_torque", positive("max_torque", self.max_torque))


@dataclass(frozen=True)
class Plan:
    """A plan and its replay on the full model.

    Attributes
    ----------
    scenario : Scenario
        The start scenario with the plan's :class:`Schedule` as its control and its horizon
        [0, end of the plan]: ``rollerracer.simulate(plan.scenario)`` is the replay.
    run : Trajectory
        The replay.
    target : Target
    position_error : float
        |P(end) - target| in body lengths (c1 + c2).
    heading_error : float or None
        |psi(end) - psi_target| (wrapped), in radians; None without a target heading.
    end_speed : float
        |v1| at the end, in body lengths per time unit.
    max_phi, max_dphi, max_torque : float
        The largest |phi|, |phi'| and |hinge torque| on the replay's samples (torque NaN
        when the run has none).
    """

    scenario: Scenario
    run: Trajectory
    target: Target
    position_error: float
    heading_error: float | None
    end_speed: float
    max_phi: float
    max_dphi: float
    max_torque: float

    @property
    def schedule(self) -> Schedule:
        """The plan's control."""
        return self.scenario.control  # type: ignore[return-value]

    def motor_table(self, rate: float) -> tuple[tuple[str, ...], np.ndarray]:
        """phi(t), phi'(t) and the hinge torque at ``rate`` samples per time unit: the command
        of a real hinge motor, from a run of the plan on those times.

        Returns
        -------
        names, values
            the column names (``t``, ``phi``, ``dphi``[, ``torque``]) and the rows.
        """
        rate = positive("rate", rate)
        t_end = float(self.scenario.t_end)
        count = int(math.floor(t_end * rate + 1e-9)) + 1
        if count > MAX_SAMPLES:
            raise InvalidParameterError(f"rate = {rate!r} gives {count} samples over the plan's "
                                        f"{t_end:.6g}; at most {MAX_SAMPLES}")
        times = np.arange(count) / rate
        run = simulate(self.scenario, t_eval=times)
        names = tuple(n for n in ("t", "phi", "dphi", "torque") if n in run.columns)
        return names, np.column_stack([run[n] for n in names])

    @property
    def end(self) -> tuple[float, float, float]:
        """(x, y, psi) at the end of the replay."""
        return float(self.run["x"][-1]), float(self.run["y"][-1]), float(self.run["psi"][-1])


def _wrap(angle):
    return (np.asarray(angle) + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class _Layout:
    """A plan's discrete choices and its continuous parameters.

    ``x`` holds alpha1, beta1[, alpha2, beta2], b3[, d3]; ``n`` the whole periods per gait.
    """

    n: tuple[int, ...]
    x: tuple[float, ...]
    rest: bool

    def unpack(self):
        k = len(self.n)
        gaits = [(self.x[2 * i], self.x[2 * i + 1]) for i in range(k)]
        b3 = self.x[2 * k]
        d3 = None if self.rest else self.x[2 * k + 1]
        return gaits, b3, d3


class _Planner:
    """One planning request (see :func:`plan`)."""

    def __init__(self, scenario: Scenario, target: Target, rest: bool, limits: Limits,
                 report: Callable[[str], None]) -> None:
        self.scenario, self.target, self.rest, self.limits = scenario, target, rest, limits
        self.report = report
        p = scenario.params
        self.model = Model(p)
        self.length = p.c1 + p.c2
        control = scenario.control
        self.Omega = float(getattr(control, "Omega", 2.0 * math.pi / float(control.period)))
        self.T = 2.0 * math.pi / self.Omega
        alpha0 = abs(float(getattr(control, "alpha", 0.5)))
        # amplitude bound: phi within phi_max with room to turn, phi' at most 70 % of its bound
        # inside a gait (the blends add up to 15/8 (width)/T)
        self.alpha_max = min(alpha0, 0.6 * limits.phi_max, 0.7 * limits.dphi_max / self.Omega)
        self.state = scenario.state
        self.rest_speed = REST_SPEED * self.length
        self.z_target = complex(target.x, target.y)

    # -- the search on the primitives --------------------------------------------------------
    def _coast_end(self, b3: float, z, psi, u, tau=None):
        """End poses of coasts with the hinge at b3 from the states (z, psi, u); tau: times
        (broadcast on a last axis) or None for a rest coast."""
        if tau is None:
            c = coast_decay(self.model, b3)
            goal = REST_FRACTION * self.rest_speed
            tau = np.log(np.maximum(np.abs(u), goal) / goal) / c
            motion = coast(self.model, b3, u, tau)
        else:
            motion = coast(self.model, b3, u[..., None], tau)
            z, psi = z[..., None], psi[..., None]
        return z + np.exp(1j * psi) * motion.displacement, psi + motion.rotation, tau

    def _cost(self, z, psi):
        cost = (np.abs(z - self.z_target) / (POSITION_TOL * self.length)) ** 2
        if self.target.psi is not None:
            cost = cost + (_wrap(psi - self.target.psi) / HEADING_TOL) ** 2
        return cost

    def search(self, alpha: float) -> list[_Layout]:
        """The best few layouts by the primitives (blends neglected)."""
        s = self.state
        b_max = self.limits.phi_max - alpha
        betas = np.linspace(-b_max, b_max, _BETAS)
        coast_angles = np.linspace(-self.limits.phi_max, self.limits.phi_max, _COAST_ANGLES)
        taus = self.T * np.geomspace(1.0, 200.0 / self.T, _COAST_TIMES)
        z0, psi0, u0 = complex(s.x, s.y), float(s.psi), float(s.v1)
        prims = [gait_primitive(self.model, alpha, b, self.Omega) for b in betas]
        # first gait: (beta1, n1) -> states, shape (betas, periods)
        first = [p.advance(z0, psi0, u0, _MAX_PERIODS_1) for p in prims]
        z1 = np.stack([f[0] for f in first], axis=1)  # (n1, beta1)
        psi1 = np.stack([f[1] for f in first], axis=1)
        u1 = np.stack([f[2] for f in first], axis=1)
        pool = [(z1, psi1, u1, 1)]
        n1 = np.arange(1, _MAX_PERIODS_1 + 1)
        periods = {1: n1[:, None]}
        if self.target.psi is not None:
            second = [p.advance(z1, psi1, u1, _MAX_PERIODS_2) for p in prims]
            pool.append(tuple(np.stack([f[i] for f in second], axis=1) for i in range(3)) + (2,))
            n2 = np.arange(1, _MAX_PERIODS_2 + 1)
            periods[2] = n2[:, None, None, None] + n1[None, None, :, None]
        if not self.rest:
            periods = {k: v[..., None] for k, v in periods.items()}
        self.report(f"searching {sum(a[0].size for a in pool) * _COAST_ANGLES} gait sequences "
                    f"(alpha = {alpha:.3g} rad)")
        found = []
        for z, psi, u, kind in pool:
            for b3 in coast_angles:
                ze, pe, tau = self._coast_end(b3, z, psi, u, None if self.rest else taus)
                # prefer short plans: a small price per period (and per period of coasting)
                cost = self._cost(ze, pe) + 0.2 * periods[kind]
                if not self.rest:
                    cost = cost + 0.05 * taus / self.T
                flat = np.argsort(cost, axis=None)[:_CANDIDATES]
                for index in flat:
                    idx = np.unravel_index(index, cost.shape)
                    found.append((float(cost[idx]), kind, idx, float(b3), tau, taus))
        found.sort(key=lambda item: item[0])
        layouts = []
        for _, kind, idx, b3, _tau, taus_ in found:
            if kind == 1:
                n1, j1 = idx[0], idx[1]
                n, x = (n1 + 1,), [alpha, betas[j1]]
            else:
                n2, j2, n1, j1 = idx[0], idx[1], idx[2], idx[3]
                n, x = (n1 + 1, n2 + 1), [alpha, betas[j1], alpha, betas[j2]]
            x.append(b3)
            if not self.rest:
                x.append(float(taus_[idx[-1]]))
            layout = _Layout(tuple(int(v) for v in n), tuple(float(v) for v in x), self.rest)
            if layout not in layouts:
                layouts.append(layout)
            if len(layouts) == _CANDIDATES:
                break
        return layouts

    # -- the schedule and its runs ----------------------------------------------------------
    def schedule(self, layout: _Layout, d3: float | None = None) -> Schedule:
        """The layout's schedule (a rest coast of length d3 when given)."""
        gaits, b3, d = layout.unpack()
        segments = [Segment(Harmonic(alpha=a, Omega=self.Omega, beta=b), periods=n)
                    for (a, b), n in zip(gaits, layout.n, strict=True)]
        duration = d if d is not None else d3
        segments.append(Segment(Hold(b3, period=self.T), duration=max(duration, self.T)))
        return Schedule(tuple(segments), blend=self.T)

    def _scenario(self, schedule: Schedule, t_end: float) -> Scenario:
        return self.scenario.replace(control=schedule, t0=0.0, t_end=t_end)

    def evaluate(self, layout: _Layout) -> tuple[complex, float, float]:
        """End pose and speed of a layout: the full model up to the end of the coast's blend,
        the exact coast after it."""
        gaits, b3, d3 = layout.unpack()
        head = self.T * sum(layout.n) + self.T  # the coast's blend ends here
        schedule = self.schedule(layout, 2.0 * self.T)
        run = simulate(self._scenario(schedule, head), samples=2, **_REFINE_OPTIONS)
        z = complex(run["x"][-1], run["y"][-1])
        psi, u = float(run["psi"][-1]), float(run["v1"][-1])
        if self.rest:
            ze, pe, _ = self._coast_end(b3, np.array(z), np.array(psi), np.array(u))
            speed = REST_FRACTION * self.rest_speed
        else:
            remaining = np.array([max(d3 - self.T, 0.0)])
            ze, pe, _ = self._coast_end(b3, np.array(z), np.array(psi), np.array(u), remaining)
            speed = float(coast(self.model, b3, u, remaining[0]).speed)
        return complex(np.ravel(ze)[0]), float(np.ravel(pe)[0]), abs(speed)

    def residual(self, layout: _Layout) -> np.ndarray:
        z, psi, _ = self.evaluate(layout)
        r = [(z.real - self.target.x) / (POSITION_TOL * self.length),
             (z.imag - self.target.y) / (POSITION_TOL * self.length)]
        if self.target.psi is not None:
            r.append(float(_wrap(psi - self.target.psi)) / HEADING_TOL)
        return np.array(r)

    def bounds(self, layout: _Layout) -> tuple[np.ndarray, np.ndarray]:
        k = len(layout.n)
        b_max = self.limits.phi_max - self.alpha_max
        lo = [v for _ in range(k) for v in (0.2 * self.alpha_max, -b_max)]
        hi = [v for _ in range(k) for v in (self.alpha_max, b_max)]
        lo.append(-self.limits.phi_max)
        hi.append(self.limits.phi_max)
        if not self.rest:
            lo.append(self.T * 1.001)
            hi.append(400.0 * self.T)
        return np.array(lo), np.array(hi)

    def refine(self, layout: _Layout) -> tuple[_Layout, float]:
        """Damped Gauss-Newton (Levenberg-Marquardt) with forward differences on the full
        model, inside the bounds; stops once every residual is within half its tolerance."""
        lo, hi = self.bounds(layout)
        x = np.clip(np.array(layout.x), lo, hi)
        scale = hi - lo

        def at(v):
            return _Layout(layout.n, tuple(float(a) for a in v), layout.rest)

        r = self.residual(at(x))
        damping = 1e-3
        for iteration in range(_ITERATIONS):
            self.report(f"  refining n = {layout.n}: iteration {iteration + 1}, error "
                        f"{np.max(np.abs(r)):.3g} x tolerance")
            if np.max(np.abs(r)) <= 0.5:
                break
            J = np.empty((r.size, x.size))
            for i in range(x.size):
                h = 1e-3 * scale[i]
                step = x.copy()
                step[i] = step[i] + h if step[i] + h <= hi[i] else step[i] - h
                J[:, i] = (self.residual(at(step)) - r) / (step[i] - x[i])
            improved = False
            while damping < 1e6:
                A = J.T @ J
                A = A + damping * np.diag(np.diag(A) + 1e-12)
                trial = np.clip(x - np.linalg.lstsq(A, J.T @ r, rcond=None)[0], lo, hi)
                try:
                    r_trial = self.residual(at(trial))
                except RollerRacerError:
                    damping *= 8.0
                    continue
                if r_trial @ r_trial < r @ r:
                    x, r, improved = trial, r_trial, True
                    damping = max(damping / 8.0, 1e-6)
                    break
                damping *= 8.0
            if not improved:
                break
        return at(x), float(np.max(np.abs(r)))

    def replay(self, layout: _Layout) -> Plan:
        """The final schedule run by :func:`simulate` over the whole plan."""
        gaits, b3, d3 = layout.unpack()
        if self.rest:
            z, psi, u = self._head_state(layout)
            goal = REST_FRACTION * self.rest_speed
            d3 = self.T + math.log(max(abs(u), goal) / goal) / coast_decay(self.model, b3)
        schedule = self.schedule(layout, d3)
        t_end = schedule.duration
        samples = max(2001, int(_SAMPLES_PER_PERIOD * t_end / self.T) + 1)
        run = simulate(self._scenario(schedule, t_end), samples=samples)
        end = complex(run["x"][-1], run["y"][-1])
        heading = None if self.target.psi is None else \
            abs(float(_wrap(run["psi"][-1] - self.target.psi)))
        torque = float(np.max(np.abs(run["torque"]))) if "torque" in run.columns else math.nan
        return Plan(self._scenario(schedule, t_end), run, self.target,
                    abs(end - self.z_target) / self.length, heading,
                    abs(float(run["v1"][-1])) / self.length,
                    float(np.max(np.abs(run["phi"]))), float(np.max(np.abs(run["dphi"]))),
                    torque)

    def _head_state(self, layout: _Layout):
        head = self.T * sum(layout.n) + self.T
        run = simulate(self._scenario(self.schedule(layout, 2.0 * self.T), head), samples=2)
        return complex(run["x"][-1], run["y"][-1]), float(run["psi"][-1]), float(run["v1"][-1])

    def feasible(self, result: Plan) -> list[str]:
        """What the replay breaks: the tolerances, the rest speed, the limits."""
        broken = []
        if result.position_error > POSITION_TOL:
            broken.append(f"ends {result.position_error:.3g} body lengths from the target")
        if result.heading_error is not None and result.heading_error > HEADING_TOL:
            broken.append(f"ends {math.degrees(result.heading_error):.3g} degrees off")
        if self.rest and result.end_speed > REST_SPEED:
            broken.append(f"ends at {result.end_speed:.3g} body lengths per second")
        if result.max_phi > self.limits.phi_max * (1 + 1e-9):
            broken.append(f"|phi| reaches {result.max_phi:.3g} rad")
        if result.max_dphi > self.limits.dphi_max:
            broken.append(f"|phi'| reaches {result.max_dphi:.3g}")
        if self.limits.max_torque is not None and result.max_torque > self.limits.max_torque:
            broken.append(f"the hinge torque reaches {result.max_torque:.3g}")
        return broken


def plan(scenario: Scenario, target: Target, *, rest: bool = False,
         limits: Limits | None = None,
         report: Callable[[str], None] | None = None) -> Plan:
    """Plan a hinge motion from the scenario's initial state to ``target``.

    Parameters
    ----------
    scenario : Scenario
        The racer, its start state (pose and speed ``v1``) and a gait whose frequency the
        plan keeps (and whose amplitude bounds the plan's); prescribed-angle hinge, no floor.
    target : Target
        Where the hinge P should end, optionally with a heading.
    rest : bool
        End at rest: below 0.05 body lengths per time unit. Needs viscous friction.
    limits : Limits, optional
        |phi|, |phi'| and hinge-torque limits (default ``Limits()``).
    report : callable, optional
        Called with a line of progress while the plan is searched.

    Returns
    -------
    Plan
        The plan and its replay, which is within 0.1 body length (and 5 degrees) of the
        target and inside the limits.

    Raises
    ------
    PlanError
        The request cannot be planned (rest without friction, a floor, a torque-driven
        hinge) or no plan found meets the tolerances and limits; the message says what would
        make it feasible.
    """
    limits = Limits() if limits is None else limits
    report = report if report is not None else (lambda line: None)
    if scenario.floor is not None:
        raise PlanError("planning on a Coulomb floor (--mu) is not built yet: plan without "
                        "the floor (the wheels roll without slipping)")
    if not hasattr(scenario.control, "phi"):
        raise PlanError(f"the planner drives a prescribed hinge angle, got the control kind "
                        f"{scenario.control.kind!r}: start from a preset with a gait")
    if rest and not scenario.params.has_friction:
        raise PlanError("--rest needs friction to stop the racer, and this racer has none "
                        "(k1 = k2 = 0): use viscous friction (kappa1, kappa2 > 0, e.g. "
                        "--preset toy_rolling)")
    if limits.max_torque is not None and scenario.physical is None:
        raise PlanError("--max-torque needs a physical racer (a [physical] table, e.g. "
                        "--preset toy_rolling): the reduced equations have no torque scale")
    if scenario.state.phi is not None or scenario.state.dphi is not None:
        scenario = scenario.replace(state=State(scenario.state.v1, scenario.state.psi,
                                                scenario.state.x, scenario.state.y))
    planner = _Planner(scenario, target, rest, limits, report)
    best: Plan | None = None
    best_broken: list[str] = []
    gentlest = {"torque": math.inf, "dphi": math.inf}  # the least any replay needed
    alpha = planner.alpha_max
    for _attempt in range(3):
        layouts = planner.search(alpha)
        for layout in layouts:
            refined, error = planner.refine(layout)
            if error > 1.5:
                continue
            result = planner.replay(refined)
            broken = planner.feasible(result)
            report(f"replay of n = {layout.n}: {result.position_error:.3g} body lengths, "
                   + ("" if result.heading_error is None else
                      f"{math.degrees(result.heading_error):.3g} degrees, ")
                   + f"{result.end_speed:.3g} body lengths/s at the end")
            if not broken:
                return result
            gentlest["dphi"] = min(gentlest["dphi"], result.max_dphi)
            if not math.isnan(result.max_torque):
                gentlest["torque"] = min(gentlest["torque"], result.max_torque)
            if best is None or len(broken) < len(best_broken) or \
                    result.position_error < best.position_error:
                best, best_broken = result, broken
            if any(word in " ".join(broken) for word in ("phi'", "torque")):
                break  # a smaller amplitude next
        alpha *= 0.7
        planner.alpha_max = alpha
    if best is None:
        raise PlanError(
            f"no plan reaches ({target.x:g}, {target.y:g}"
            + ("" if target.psi is None else f", {math.degrees(target.psi):.3g} deg")
            + ") within 0.1 body length and 5 degrees: a target farther from the start (the "
            "racer needs room to turn: about 2 body lengths) or a larger --phi-max would make "
            "it feasible")
    hints = []
    if any("torque" in b for b in best_broken):
        hints.append(f"a --max-torque of {gentlest['torque']:.3g} (what the gentlest plan "
                     "tried needs)")
    if any("phi'" in b for b in best_broken):
        hints.append(f"a --dphi-max of {gentlest['dphi']:.3g} (what the gentlest plan tried "
                     "needs)")
    if not hints:
        hints.append("a target farther from the start or a larger --phi-max")
    raise PlanError(f"no feasible plan: the best replay {', '.join(best_broken)}; "
                    f"{' or '.join(hints)} would make it feasible")
