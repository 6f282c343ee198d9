"""The best periodic gait: Fourier coefficients of phi that maximise a measure of progress.

The gait is phi(t) = a0 + sum_{n=1}^{N} (C_n cos(n Omega t) + S_n sin(n Omega t)) at the base
problem's Omega. Constraints, imposed at ``PHASES`` phases of a period (then checked on 8192
and, if needed, the coefficients are scaled down to hold exactly there):

* |phi| <= phi_max   (linear in the coefficients),
* sign(S1(0)) S1(phi) >= s1_min,  S1 = c1 cos(phi) + c2   (bounded away from the singularity).

Objectives (maximised):

* ``speed_gain`` -- (b) the speed gained per period without friction (Proposition 1; the base
  must have k1 = k2 = 0); evaluated for whole batches of gaits by
  :func:`~rollerracer.analysis.grid.grid_quantities`, which also gives central-difference
  gradients in one call;
* ``attractor_speed`` -- (a) the mean speed on the periodic attractor with friction, |d| / T
  with d the displacement of P over one period on the attractor (the base must have friction);
* ``distance_per_work`` -- (c) |d| / W, the displacement of P over one period per unit hinge
  work W over it (:mod:`rollerracer.analysis.energy`): on the attractor with friction, over the
  first period from rest without (W is then the kinetic energy gained); the inverse of the
  cost of transport. It needs a speed to reach (``min_speed``, a constraint on distance / T):
  without one the best gait is the vanishing one. One ODE run per gait, so the harmonic scan
  is coarser (11 x 11).

The time origin is fixed by C_1 = 0 (the first harmonic is a sine, as in the harmonic gaits):
both objectives are measured from phase 0 -- the speed gain per period from rest, the
displacement between the period starts on the attractor (when the attractor circles, the
period starts sampled at another phase lie on a circle of another radius) -- so without this a
time shift of the same gait would count as a better gait. ``dphi_max`` optionally bounds
|phi'| as well (linear too): the gain per period rewards higher harmonics, which are faster
strokes at the same amplitude.

Multi-start SLSQP (scipy.optimize), seeded: the starts are random feasible coefficient vectors
plus the best harmonic gait alpha sin(Omega t) + beta with |alpha| + |beta| <= phi_max (itself
found by a dense scan and SLSQP over (alpha, beta)), so the Fourier optimum is never worse
than the best harmonic gait; :class:`GaitResult` reports both.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import finite_float, integer_at_least
from ..analysis.grid import grid_quantities
from ..control import Fourier, Harmonic
from ..errors import InvalidParameterError, RollerRacerError
from ..params import ReducedParams
from .catalogue import quantity
from .quantities import attractor_motion, hinge_energy

__all__ = ["GaitResult", "optimize_gait", "OBJECTIVES", "gait_values", "MAX_HARMONICS",
           "MAX_STARTS"]

#: phases per period at which the constraints are imposed
PHASES = 256
#: the most harmonics of a gait (the constraints' PHASES phases would resolve up to 127): each
#: SLSQP step in 2N + 1 coefficients evaluates 2 (2N + 1) gaits for its gradient, and one
#: start of the fig3 problem took 6 s at N = 4, 11 s at N = 16 and 230 s at N = 32
MAX_HARMONICS = 32
#: the most starts of the local optimiser (each one a full SLSQP run from its own start)
MAX_STARTS = 256
_CHECK_PHASES = 8192
OBJECTIVES = {
    "speed_gain": "speed gained per period without friction",
    "attractor_speed": "mean speed |d|/T on the periodic attractor with friction",
    "distance_per_work": "distance travelled by P per unit hinge work over a period "
                         "(on the attractor with friction; the first period from rest without)",
}
#: accuracy of the one-period runs behind distance_per_work (relative; far below the
#: differences between gaits that the optimiser resolves, and 5x cheaper than rtol 1e-12)
ENERGY_RTOL = 1e-9
#: samples of those runs (the objective does not depend on them: work, distance are exact)
ENERGY_SAMPLES = 3


@dataclass(frozen=True)
class GaitResult:
    """The best Fourier gait and the best harmonic gait of the same amplitude bound."""

    objective: str
    control: Fourier
    value: float
    harmonic: Harmonic
    harmonic_value: float
    phi_max: float
    s1_min: float
    starts: int
    evaluations: int
    min_speed: float | None = None

    @property
    def improvement(self) -> float:
        """value - harmonic_value (>= 0)."""
        return self.value - self.harmonic_value

    def table(self) -> str:
        """A Markdown table of both gaits: coefficients, max |phi|, min S1 and the objective."""
        rows = ["| gait | a0 | cos | sin | objective |", "|---|---|---|---|---|"]
        c = self.control
        h = self.harmonic
        rows.append(f"| best Fourier (N = {len(c.sin)}) | {c.a0:.6g} | "
                    f"{', '.join(f'{v:.6g}' for v in c.cos)} | "
                    f"{', '.join(f'{v:.6g}' for v in c.sin)} | {self.value:.8g} |")
        rows.append(f"| best harmonic | {h.beta:.6g} | — | {h.alpha:.6g} | "
                    f"{self.harmonic_value:.8g} |")
        rel = self.improvement / abs(self.harmonic_value) if self.harmonic_value else math.inf
        return "\n".join(rows) + (
            f"\n\nObjective: {OBJECTIVES[self.objective]}; |phi| <= {self.phi_max:g}, "
            f"|S1| >= {self.s1_min:g}"
            + (f", speed distance/T >= {self.min_speed:g}" if self.min_speed else "")
            + f". The Fourier gait is better by {self.improvement:.6g} "
            f"({100 * rel:.3g} %).")

    def as_config(self, base) -> dict[str, Any]:
        """A configuration (``simulate --config``) of the base problem with the best gait: the
        base scenario's exact table ([physical] and [floor] included) with the gait."""
        scenario = base.scenario.replace(control=self.control)
        return {
            **scenario.as_config(),
            "name": f"{base.name}-best-{self.objective}",
            "description": f"best Fourier gait for {OBJECTIVES[self.objective]} "
                           f"(value {self.value:.8g}; best harmonic {self.harmonic_value:.8g}); "
                           f"base: {base.scenario.label}",
        }


def _phase_matrix(harmonics: int, phases: int) -> np.ndarray:
    """Rows: phi at the phases as a linear map of x = (a0, C_1..C_N, S_1..S_N)."""
    theta = 2 * np.pi * np.arange(phases) / phases
    k = np.arange(1, harmonics + 1)
    return np.hstack([np.ones((phases, 1)), np.cos(np.outer(theta, k)),
                      np.sin(np.outer(theta, k))])  # fmt: skip


def _rate_matrix(harmonics: int, phases: int, omega: float) -> np.ndarray:
    """Rows: phi' at the phases as a linear map of x."""
    theta = 2 * np.pi * np.arange(phases) / phases
    k = np.arange(1, harmonics + 1)
    return omega * np.hstack([np.zeros((phases, 1)), -k * np.sin(np.outer(theta, k)),
                              k * np.cos(np.outer(theta, k))])  # fmt: skip


def _control(x: np.ndarray, omega: float, harmonics: int) -> Fourier:
    return Fourier(Omega=omega, a0=float(x[0]), cos=tuple(map(float, x[1:1 + harmonics])),
                   sin=tuple(map(float, x[1 + harmonics:])))  # fmt: skip


def gait_efficiency(params: ReducedParams, control) -> tuple[float, float]:
    """(distance per unit hinge work, distance / T) over one period: on the attractor with
    friction, the first period from rest without (at :data:`ENERGY_RTOL`)."""

    energy = hinge_energy(params, control, rtol=ENERGY_RTOL, samples=ENERGY_SAMPLES)
    return quantity("distance_per_work").extract(energy), energy["distance"] / control.period


def gait_values(objective: str, params: ReducedParams, omega: float, X: np.ndarray,
                harmonics: int, min_speed: float | None = None) -> np.ndarray:  # fmt: skip
    """The objective at each row of X = (a0, C_1..C_N, S_1..S_N); NaN where it fails (and,
    for distance_per_work, where the speed distance / T is below ``min_speed``)."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    if objective == "speed_gain":

        values = {"a0": X[:, 0]}
        for n in range(harmonics):
            values[f"cos{n + 1}"] = X[:, 1 + n]
            values[f"sin{n + 1}"] = X[:, 1 + harmonics + n]
        res = grid_quantities(values, Fourier(Omega=omega), ("gain",), base=params)
        return np.where(res.converged, res.gain, np.nan)

    if objective == "attractor_speed":
        extract = quantity("attractor_speed").extract

        def evaluate(control):
            return extract(attractor_motion(params, control))
    else:
        def evaluate(control):
            ratio, speed = gait_efficiency(params, control)
            return ratio if min_speed is None or speed >= min_speed else np.nan

    out = np.full(X.shape[0], np.nan)
    for i, x in enumerate(X):
        try:
            out[i] = evaluate(_control(x, omega, harmonics))
        except RollerRacerError:
            pass
    return out


def _check_objective(objective: str, params: ReducedParams) -> None:
    if objective not in OBJECTIVES:
        raise InvalidParameterError(f"unknown objective {objective!r}; known: "
                                    f"{', '.join(OBJECTIVES)}")  # fmt: skip
    if objective == "speed_gain" and params.has_friction:
        raise InvalidParameterError(
            f"speed_gain is the gain without friction: the base has k1={params.k1!r}, "
            f"k2={params.k2!r} (set k1 = k2 = 0)")  # fmt: skip
    if objective == "attractor_speed" and not params.has_friction:
        raise InvalidParameterError("attractor_speed needs friction (k1 > 0 or k2 > 0): "
                                    "without it there is no attractor")  # fmt: skip


def _solve(f: Callable, jac, x0, constraints, bounds):
    from scipy.optimize import minimize

    return minimize(f, x0, jac=jac, method="SLSQP", constraints=constraints, bounds=bounds,
                    options={"maxiter": 200, "ftol": 1e-12})  # fmt: skip


def optimize_gait(params: ReducedParams, omega: float, objective: str = "speed_gain", *,
                  harmonics: int = 2, phi_max: float = 1.0, s1_min: float = 0.1,
                  starts: int = 8, seed: int = 0, a0: float | None = None,
                  dphi_max: float | None = None,
                  min_speed: float | None = None) -> GaitResult:  # fmt: skip
    """Maximise ``objective`` over gaits of ``harmonics`` harmonics (see the module docstring).

    ``a0`` fixes the mean angle (None: free). ``min_speed`` (distance_per_work only, required
    there) is the speed distance / T the gait must reach. Raises InvalidParameterError on bad
    arguments.
    """
    _check_objective(objective, params)
    if objective == "distance_per_work":
        if min_speed is None or not (math.isfinite(min_speed) and min_speed > 0):
            raise InvalidParameterError(
                f"distance_per_work needs min_speed > 0, got {min_speed!r}: without a speed "
                "to reach, the best gait is the vanishing one (the work falls faster than "
                "the distance as the amplitude goes to 0)")  # fmt: skip
    elif min_speed is not None:
        raise InvalidParameterError(
            f"min_speed (got {min_speed!r}) applies to distance_per_work only, "
            f"not to {objective}")  # fmt: skip
    for name, value in (("phi_max", phi_max), ("s1_min", s1_min), ("omega", omega)):
        if not (math.isfinite(value) and value > 0):
            raise InvalidParameterError(f"{name} must be a finite number > 0, got {value!r}")
    integer_at_least("harmonics", harmonics, 1)
    if harmonics > MAX_HARMONICS:
        raise InvalidParameterError(
            f"harmonics must be at most {MAX_HARMONICS} (the budget MAX_HARMONICS of the "
            f"optimiser: its work grows fast with the coefficients), got {harmonics!r}")
    if isinstance(starts, bool) or not isinstance(starts, int) or starts < 1:
        raise InvalidParameterError(f"starts must be an integer >= 1, got {starts!r}")
    if starts > MAX_STARTS:
        raise InvalidParameterError(
            f"starts must be at most {MAX_STARTS} (the budget MAX_STARTS, each start one "
            f"SLSQP run), got {starts!r}")
    sign = 1.0 if params.c1 + params.c2 > 0 else -1.0
    if sign * (params.c1 + params.c2) < s1_min:
        raise InvalidParameterError(f"s1_min = {s1_min!r} is above |S1(0)| = "
                                    f"{abs(params.c1 + params.c2)!r}: no gait is feasible")
    if a0 is not None:
        a0 = finite_float("a0", a0)
        if abs(a0) > phi_max:
            raise InvalidParameterError(f"a0 = {a0!r} is beyond phi_max = {phi_max!r}: the "
                                        "mean angle of a gait with |phi| <= phi_max")
        # a gait with mean a0 takes the value a0 (intermediate values): S1 must allow it
        s1 = params.c1 * math.cos(a0) + params.c2
        if sign * s1 < s1_min:
            raise InvalidParameterError(
                f"a0 = {a0!r} gives S1 = {s1:.6g}, and a gait needs S1 of the sign of S1(0) "
                f"with |S1| >= s1_min = {s1_min!r}: every gait of mean a0 takes the angle "
                "a0, so none is feasible")
    count = [0]

    def values(X, n=harmonics):
        X = np.atleast_2d(X)
        count[0] += X.shape[0]
        return gait_values(objective, params, omega, X, n, min_speed)

    cache: dict[bytes, tuple[float, float]] = {}

    def efficiency(x):  # (objective, speed) of one gait, once per gait
        key = np.asarray(x, dtype=float).tobytes()
        if key not in cache:
            count[0] += 1
            try:
                cache[key] = gait_efficiency(params, _control(x, omega, harmonics))
            except RollerRacerError:
                cache[key] = (np.nan, np.nan)
        return cache[key]

    if dphi_max is not None and not (math.isfinite(dphi_max) and dphi_max > 0):
        raise InvalidParameterError(f"dphi_max must be a finite number > 0, got {dphi_max!r}")
    scan = 11 if objective == "distance_per_work" else 41
    harmonic, h_value = _best_harmonic(values, params, omega, phi_max, s1_min, sign, a0,
                                       dphi_max, scan)  # fmt: skip
    d = 1 + 2 * harmonics
    A = _phase_matrix(harmonics, PHASES)

    def f(x):
        v = efficiency(x)[0] if objective == "distance_per_work" else values(x)[0]
        return -v if np.isfinite(v) else 1e6

    jac = None
    if objective == "speed_gain":
        def jac(x, h=1e-6):  # central differences, all in one vectorised call
            E = np.eye(d) * h
            v = values(np.vstack([x + E, x - E]))
            g = -(v[:d] - v[d:]) / (2 * h)
            return np.where(np.isfinite(g), g, 0.0)

    D = _rate_matrix(harmonics, PHASES, omega)
    cons = [{"type": "ineq", "fun": lambda x: phi_max - A @ x, "jac": lambda x: -A},
            {"type": "ineq", "fun": lambda x: phi_max + A @ x, "jac": lambda x: A},
            {"type": "ineq",
             "fun": lambda x: sign * (params.c1 * np.cos(A @ x) + params.c2) - s1_min,
             "jac": lambda x: (-sign * params.c1 * np.sin(A @ x))[:, None] * A}]
    if objective == "distance_per_work":  # the speed to reach (SLSQP's own differences)
        cons.append({"type": "ineq", "fun": lambda x: np.nan_to_num(
            efficiency(x)[1] - min_speed, nan=-1.0)})
    if dphi_max is not None:
        cons += [{"type": "ineq", "fun": lambda x: dphi_max - D @ x, "jac": lambda x: -D},
                 {"type": "ineq", "fun": lambda x: dphi_max + D @ x, "jac": lambda x: D}]
    bounds = [(a0, a0) if a0 is not None else (-phi_max, phi_max), (0.0, 0.0)] + \
        [(-phi_max, phi_max)] * (2 * harmonics - 1)  # C_1 = 0 fixes the time origin
    rng = np.random.default_rng(seed)
    x_h = np.zeros(d)
    x_h[0], x_h[1 + harmonics] = harmonic.beta, harmonic.alpha
    candidates = [x_h]
    for _ in range(starts - 1):
        x = rng.uniform(-phi_max, phi_max, d) / np.sqrt(d)
        x[1] = 0.0
        if a0 is not None:
            x[0] = a0
        candidates.append(_feasible(x, phi_max, params, s1_min, sign, omega, dphi_max))
    best_x, best_v = x_h, h_value
    for x0 in candidates:
        res = _solve(f, jac, x0, cons, bounds)
        x = _feasible(res.x, phi_max, params, s1_min, sign, omega, dphi_max)
        v = values(x)[0]
        if np.isfinite(v) and v > best_v:
            best_x, best_v = x, v
    return GaitResult(objective, _control(best_x, omega, harmonics), float(best_v), harmonic,
                      float(h_value), phi_max, s1_min, starts, count[0], min_speed)  # fmt: skip


def _feasible(x, phi_max, params, s1_min, sign, omega, dphi_max) -> np.ndarray:
    """x scaled towards 0 until the constraints hold on a fine set of phases."""
    x = np.array(x, dtype=float)
    n = (x.size - 1) // 2
    A = _phase_matrix(n, _CHECK_PHASES)
    D = _rate_matrix(n, _CHECK_PHASES, omega)
    for _ in range(60):
        phi = A @ x
        ok_phi = np.max(np.abs(phi)) <= phi_max
        ok_s1 = np.min(sign * (params.c1 * np.cos(phi) + params.c2)) >= s1_min
        rate = np.max(np.abs(D @ x))
        ok_d = dphi_max is None or rate <= dphi_max
        if ok_phi and ok_s1 and ok_d:
            return x
        scale = 0.98 if ok_phi and ok_d else min(
            phi_max / np.max(np.abs(phi)), dphi_max / rate if dphi_max else 1.0)
        x = x * min(scale, 1 - 1e-12)
    return np.zeros_like(x)


def _best_harmonic(values, params, omega, phi_max, s1_min, sign, a0, dphi_max, scan=41):
    """The best alpha sin(Omega t) + beta with |alpha| + |beta| <= phi_max (and the S1 and
    |phi'| bounds): a ``scan`` x ``scan`` scan, then Nelder-Mead from its best point."""
    from scipy.optimize import minimize

    def feasible(alpha, beta):
        lo, hi = beta - abs(alpha), beta + abs(alpha)
        phis = np.linspace(lo, hi, 257)
        return abs(alpha) + abs(beta) <= phi_max * (1 + 1e-12) and \
            np.min(sign * (params.c1 * np.cos(phis) + params.c2)) >= s1_min and \
            (dphi_max is None or abs(alpha) * omega <= dphi_max * (1 + 1e-12))

    alphas = np.linspace(-phi_max, phi_max, scan)
    betas = np.array([a0]) if a0 is not None else np.linspace(-phi_max, phi_max, scan)
    grid = [(a, b) for a in alphas for b in betas if feasible(a, b)]
    X = np.array([[b, 0.0, a] for a, b in grid])  # (a0, C1, S1)
    v = values(X, 1)
    v = np.where(np.isfinite(v), v, -np.inf)
    a, b = grid[int(np.argmax(v))]
    best = (float(v.max()), a, b)

    def f(z):
        alpha, beta = z[0], (a0 if a0 is not None else z[1])
        if not feasible(alpha, beta):
            return 1e6
        val = values(np.array([[beta, 0.0, alpha]]), 1)[0]
        return -val if np.isfinite(val) else 1e6

    z0 = [a] if a0 is not None else [a, b]
    res = minimize(f, z0, method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-13,
                                                         "maxiter": 400})  # fmt: skip
    if res.fun < -best[0]:
        alpha, beta = res.x[0], (a0 if a0 is not None else res.x[1])
        best = (-float(res.fun), float(alpha), float(beta))
    return Harmonic(best[1], omega, best[2]), best[0]
