"""One entry point for the motion of the Roller Racer: ``simulate(params, control, t_end)``.

The state integrated by the ``"ode"`` engine is (v1, psi, x, y) and, when the wheel radii
are known (``PhysicalParams`` with h1, h2), the four wheel angles of (2.2):

    v1'  = (A - C) v1 - B + D                          (2.6)
    psi' = omega = -(v1 sin phi + c2 phi') / S1         (2.7)
    x'   = v1 cos psi - v2 sin psi,   y' = v1 sin psi + v2 cos psi,   v2 = -c1 omega
    h1 phi11' = b1 omega - v1,        h1 phi12' = -b1 omega - v1
    h2 phi21' = b2 (phi' + omega) - u2,  h2 phi22' = -b2 (phi' + omega) - u2,
    u2 = v1 cos phi + v2 sin phi      (velocity of C2 along the wheels of platform 2)

The ``"periodic"`` engine (:mod:`rollerracer.periodic_engine`) uses the period map of the
linear equation instead of stepping; ``"auto"`` picks it for long horizons.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import solve_ivp

from .control import Control
from .errors import IntegrationError, InvalidParameterError
from .model import Model
from .params import PhysicalParams, ReducedParams
from .params import _as_float as _finite
from .trajectory import Trajectory

ENGINES = ("ode", "periodic", "auto")
#: horizons (in periods) beyond which ``engine="auto"`` chooses the periodic engine
AUTO_PERIODIC_AFTER = 50
DEFAULT_SAMPLES = 2001


def sample_times(t_end: float, samples: int | None, t_eval: ArrayLike | None) -> np.ndarray:
    """The output times: ``t_eval`` if given, else ``samples`` evenly spaced in [0, t_end]."""
    if t_eval is not None:
        if samples is not None:
            raise InvalidParameterError("give samples or t_eval, not both")
        times = np.asarray(t_eval, dtype=float)
        if times.ndim != 1 or times.size == 0:
            raise InvalidParameterError(f"t_eval must be a non-empty 1-D array, got {t_eval!r}")
        if not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
            raise InvalidParameterError("t_eval must be finite and strictly increasing")
        if times[0] < 0 or times[-1] > t_end:
            raise InvalidParameterError(
                f"t_eval must lie in [0, t_end] = [0, {t_end:g}], got [{times[0]:g}, {times[-1]:g}]"
            )
        return times
    samples = DEFAULT_SAMPLES if samples is None else samples
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise InvalidParameterError(f"samples must be an integer >= 2, got {samples!r}")
    times = np.linspace(0.0, t_end, int(samples))
    times[-1] = t_end
    return times


def _split_params(params: ReducedParams | PhysicalParams):
    if isinstance(params, PhysicalParams):
        return params.reduced(), params
    if isinstance(params, ReducedParams):
        return params, None
    raise InvalidParameterError(
        f"params must be ReducedParams or PhysicalParams, got {type(params).__name__}"
    )


def simulate(
    params: ReducedParams | PhysicalParams,
    control: Control,
    t_end: float,
    *,
    v1_0: float = 0.0,
    psi_0: float = 0.0,
    x_0: float = 0.0,
    y_0: float = 0.0,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    samples: int | None = None,
    t_eval: ArrayLike | None = None,
    method: str = "DOP853",
    engine: str = "ode",
) -> Trajectory:
    """Integrate the Roller Racer from t = 0 to ``t_end`` under the hinge control ``control``.

    Parameters
    ----------
    params
        Reduced (the paper's) or physical parameters; with physical parameters that give the
        wheel radii, the wheel rotation angles are integrated too.
    control
        The prescribed hinge angle phi(t) (e.g. :class:`~rollerracer.control.Harmonic`).
    t_end
        Final time (> 0); the last sample is exactly at ``t_end``.
    v1_0, psi_0, x_0, y_0
        Initial state at t = 0 (v2 and omega follow from the constraints).
    rtol, atol
        Tolerances of the integrator.
    samples, t_eval
        Output times: ``samples`` evenly spaced in [0, t_end] (default 2001) or explicit
        increasing times.
    method
        A :func:`scipy.integrate.solve_ivp` method for the ``"ode"`` engine.
    engine
        ``"ode"`` (step the ODE), ``"periodic"`` (period map) or ``"auto"``.
    """
    reduced, physical = _split_params(params)
    t_end = _finite("t_end", t_end)
    if t_end <= 0:
        raise InvalidParameterError(f"t_end must be > 0, got {t_end!r}")
    initial = {
        name: _finite(name, value)
        for name, value in (("v1_0", v1_0), ("psi_0", psi_0), ("x_0", x_0), ("y_0", y_0))
    }
    rtol, atol = _finite("rtol", rtol), _finite("atol", atol)
    if not 0 < rtol < 1 or atol <= 0:
        raise InvalidParameterError(
            f"need 0 < rtol < 1 and atol > 0, got rtol={rtol!r}, atol={atol!r}"
        )
    if engine not in ENGINES:
        raise InvalidParameterError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    times = sample_times(t_end, samples, t_eval)
    model = Model(reduced)
    model.check_control(control)
    if engine == "auto":
        engine = "periodic" if t_end > AUTO_PERIODIC_AFTER * control.period else "ode"
    if engine == "periodic":
        from .periodic_engine import simulate_periodic

        return simulate_periodic(
            model, control, times, physical=physical, rtol=rtol, atol=atol, **initial
        )
    return _simulate_ode(model, control, times, physical, rtol, atol, method, **initial)


def _simulate_ode(model, control, times, physical, rtol, atol, method, *, v1_0, psi_0, x_0, y_0):
    p = model.params
    wheels = physical is not None and physical.h1 is not None and physical.h2 is not None
    c1, c2 = p.c1, p.c2
    dv1 = model.dv1

    def rhs(t, state):
        v1, psi = state[0], state[1]
        phi, dphi, ddphi = control.phi(t), control.dphi(t), control.ddphi(t)
        sphi, cphi = math.sin(phi), math.cos(phi)
        omega = -(v1 * sphi + c2 * dphi) / (c1 * cphi + c2)
        v2 = -c1 * omega
        spsi, cpsi = math.sin(psi), math.cos(psi)
        derivative = [
            float(dv1(phi, dphi, ddphi, v1)),
            omega,
            v1 * cpsi - v2 * spsi,
            v1 * spsi + v2 * cpsi,
        ]
        if wheels:
            u2 = v1 * cphi + v2 * sphi
            h1, h2, b1, b2 = physical.h1, physical.h2, physical.b1, physical.b2
            derivative += [
                (b1 * omega - v1) / h1,
                (-b1 * omega - v1) / h1,
                (b2 * (dphi + omega) - u2) / h2,
                (-b2 * (dphi + omega) - u2) / h2,
            ]
        return derivative

    y0 = [v1_0, psi_0, x_0, y_0] + ([0.0] * 4 if wheels else [])
    t_end = float(times[-1])
    try:
        solution = solve_ivp(
            rhs, (0.0, t_end), y0, method=method, t_eval=times, rtol=rtol, atol=atol
        )
    except ValueError as error:  # e.g. an unknown method name
        raise InvalidParameterError(
            f"solve_ivp rejected the run: {error} (method={method!r})"
        ) from None
    if not solution.success:
        raise IntegrationError(
            f"integration failed at t = {solution.t[-1]:.6g}: {solution.message}"
        )
    return trajectory_from_states(
        model,
        control,
        solution.t,
        solution.y,
        engine="ode",
        method=method,
        rtol=rtol,
        atol=atol,
        nfev=int(solution.nfev),
    )


def trajectory_from_states(
    model: Model,
    control: Control,
    t: np.ndarray,
    states: np.ndarray,
    *,
    engine: str,
    method: str,
    rtol: float,
    atol: float,
    nfev: int,
) -> Trajectory:
    """Build a :class:`Trajectory` from states (v1, psi, x, y[, four wheel angles]) at times t."""
    phi, dphi, ddphi = control.phi(t), control.dphi(t), control.ddphi(t)
    v1 = states[0]
    lambda1, lambda2 = model.multipliers(phi, dphi, ddphi, v1)
    wheels = {}
    if states.shape[0] == 8:
        wheels = dict(zip(("phi11", "phi12", "phi21", "phi22"), states[4:8], strict=True))
    return Trajectory(
        t=t,
        phi=phi,
        dphi=dphi,
        v1=v1,
        v2=model.v2(phi, dphi, v1),
        omega=model.omega(phi, dphi, v1),
        psi=states[1],
        x=states[2],
        y=states[3],
        lambda1=lambda1,
        lambda2=lambda2,
        **wheels,
        params=model.params,
        control=control,
        engine=engine,
        method=method,
        rtol=rtol,
        atol=atol,
        nfev=nfev,
    )
