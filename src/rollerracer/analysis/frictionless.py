"""Section 3 of the paper made computable: the frictionless speed-up (Proposition 1).

Without friction (k1 = k2 = 0, so C = D = 0) the reduced equation (2.6) is

    v1' = A v1 - B,      A = phi' Abar(phi),      B = phi'' Bdd(phi) + phi'^2 Bd2(phi).

Integrating factor.  P(t) = exp(-int_0^t A) = exp(-int_{phi(0)}^{phi(t)} Abar dphi) depends on
phi(t) alone, hence is T-periodic, and (P v1)' = -B P gives

    v1(t) = (v1(0) - int_0^t B P) / P(t) = -(k / P(t)) t + f(t) / P(t),   k = <B P>,

with f periodic: the coefficient of t is **-k/P**, not the +k/P printed in (3.2). The exact
identity behind Proposition 1 is

    v1(t + T) - v1(t) = -k T / P(t)                      for every t,

so at the period starts (P(nT) = 1) the speed grows by the constant -k T per period.

Closed form of P.  With Den = J1 sin^2 phi + M S1^2, S1 = c1 cos phi + c2, S2 = c1 + c2 cos phi,

    -Abar = sin phi (J1 S2 + delta S1) / (S1 Den)
          = d/dphi ln(sqrt(Den) / S1) + delta sin phi / Den,

and with u = cos phi, Den = q(u) = a u^2 + b u + c, a = M c1^2 - J1, b = 2 M c1 c2,
c = J1 + M c2^2, whose discriminant is 4 a c - b^2 = 4 Dsc, Dsc = J1 M (c1^2 - c2^2) - J1^2:

    int sin phi / Den dphi = -I(cos phi),   I(u) = int du / q(u).

The printed arctan form of I is real only for Dsc > 0.  Here the difference I(u) - I(u0) is
written for every sign of Dsc without cancellation, using z = 2 (u - u0) / (2c + b (u + u0)
+ 2 a u u0) (the arctan subtraction formula, analytically continued):

    Dsc > 0:  atan2(sqrt(Dsc) * num, den) / sqrt(Dsc)       (a > 0 here; atan2 keeps the branch)
    Dsc < 0:  artanh(sqrt(-Dsc) * z) / sqrt(-Dsc)            (|sqrt(-Dsc) z| < 1 wherever Den > 0)
    Dsc = 0:  z                                              (the rational form -2/(2 a u + b))

which covers the degenerate cases too: a = 0 (J1 = M c1^2: I = ln q / b), c1 = +-c2
(Dsc = -J1^2), c2 = 0 (b = 0), c1 = 0 (S1 constant).  Normalised to P(0) = 1:

    ln P = 1/2 ln(Den / Den0) - ln(S1 / S10) - delta (I(cos phi) - I(cos phi0)).

Angular velocity and heading.  omega = g v1 + h with g = -sin phi / S1, h = -c2 phi' / S1,
so omega(t + T) - omega(t) = g(t) (v1(t + T) - v1(t)): G1(t) = (omega(t + T) - omega(t)) / T
= k sin phi / (S1 P) = k sin phi e^{-delta Delta} / sqrt(Den) with the printed (unnormalised)
P: the printed G1 has e^{+delta Delta}.  <G1> does not depend on how P is normalised (k/P
does not); in terms of the period map <G1> = Ib(T) K1(T) / T^2.  Then

    psi(t) = 1/2 <G1> t^2 + G2(t) t + F2(t)   (G2, F2 T-periodic, unique),

with, writing t = nT + s, kappa = K1(T), gamma = Ib(T), K2T = K2(T),

    G2(s) = [v1_0 kappa + K2T - kappa gamma / 2 - kappa gamma s / T + gamma K1(s)] / T,
    F2(s) = psi_0 - (s/T)(v1_0 kappa + K2T - kappa gamma/2) + kappa gamma s^2/(2 T^2)
            - gamma s K1(s) / T + v1_0 K1(s) + K2(s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..control import Control
from ..errors import InvalidParameterError
from ..model import Model, PeriodMap, chebyshev_on_period, kinematics, period_map
from ..params import ReducedParams

__all__ = [
    "OMEGA_CLASS_TOL",
    "FrictionlessAnalysis",
    "discriminant",
    "frictionless",
    "log_P_of_phi",
    "P_closed_form",
]

#: relative tolerance of |<G1>| (against the mean of |G1|) below which omega is "oscillating"
OMEGA_CLASS_TOL = 1e-8


def discriminant(params: ReducedParams) -> float:
    """J1 M (c1^2 - c2^2) - J1^2: the printed arctan form of P is real only when it is > 0."""
    p = params
    # products, not powers: a Python float's ** raises OverflowError (past 1e154), * gives inf
    return p.J1 * (p.M * (p.c1 * p.c1 - p.c2 * p.c2) - p.J1)


def _quadratic(params: ReducedParams) -> tuple[float, float, float]:
    """(a, b, c) with J1 sin^2 phi + M S1^2 = a u^2 + b u + c, u = cos phi."""
    p = params
    return p.M * p.c1 * p.c1 - p.J1, 2.0 * p.M * p.c1 * p.c2, p.J1 + p.M * p.c2 * p.c2


def _I_difference(params: ReducedParams, u: np.ndarray, u0: float) -> np.ndarray:
    """I(u) - I(u0), I = int du / (a u^2 + b u + c), for every sign of the discriminant."""
    a, b, c = _quadratic(params)
    dsc = discriminant(params)
    num = 2.0 * (u - u0)
    den = 2.0 * c + b * (u + u0) + 2.0 * a * u * u0
    if dsc > 0:
        root = np.sqrt(dsc)
        return np.arctan2(root * num, den) / root
    if dsc < 0:
        root = np.sqrt(-dsc)
        return np.arctanh(root * num / den) / root
    return num / den


def log_P_of_phi(params: ReducedParams, phi: ArrayLike, phi0: float) -> np.ndarray:
    """ln P as a function of the angle: -int_{phi0}^{phi} Abar, in closed form.

    Valid along any path of angles on which S1 keeps its sign and J1 sin^2 + M S1^2 > 0
    (what :meth:`Model.check_control` guarantees for a control).
    """
    p = params
    phi = np.asarray(phi, dtype=float)

    def den(x):
        return kinematics.mass_denominator(x, p.J1, p.M, p.c1, p.c2)

    def s1(x):
        return kinematics.S1(x, p.c1, p.c2)

    return (
        0.5 * np.log(den(phi) / den(phi0))
        - np.log(s1(phi) / s1(phi0))
        - p.delta * _I_difference(p, np.cos(phi), float(np.cos(phi0)))
    )


def P_closed_form(params: ReducedParams, control: Control, t: ArrayLike) -> np.ndarray:
    """P(t) = exp(-int_0^t A) in closed form, normalised to P(0) = 1 (T-periodic)."""
    return np.exp(log_P_of_phi(params, control.phi(t), float(control.phi(0.0))))


@dataclass(frozen=True, eq=False)
class FrictionlessAnalysis:
    """Proposition 1 and the angular velocity classes, from the period map and closed forms.

    Attributes
    ----------
    period_map
        the spectral one-period solution (see :mod:`.period_map`).
    k
        <B P> with P(0) = 1, computed from the closed form of P (independent of the period
        map, whose Ib(T) equals -k T).
    omega_tol
        the relative tolerance of :attr:`omega_class`.
    """

    period_map: PeriodMap
    k: float
    omega_tol: float = OMEGA_CLASS_TOL

    @property
    def period(self) -> float:
        return self.period_map.period

    @property
    def params(self) -> ReducedParams:
        return self.period_map.model.params

    @property
    def control(self) -> Control:
        return self.period_map.control

    def P(self, t: ArrayLike) -> np.ndarray:
        """The closed-form integrating factor P(t), P(0) = 1."""
        return P_closed_form(self.params, self.control, t)

    # --- Proposition 1 ----------------------------------------------------------------------
    @property
    def speed_gain_per_period(self) -> float:
        """v1(t + T) - v1(t) at t = nT: -k T (the same for every n and every v1(0))."""
        return -self.k * self.period

    def speed_gain(self, t: ArrayLike) -> np.ndarray:
        """v1(t + T) - v1(t) = -k T / P(t) at any t."""
        return -self.k * self.period / self.P(t)

    @property
    def mean_acceleration(self) -> float:
        """lim v1(t)/t averaged over a period: -k <1/P>."""
        pm = self.period_map
        mean_E = float(chebyshev_on_period(lambda s: np.exp(pm.Ia(s)), self.period)
                       .integ(lbnd=0.0)(self.period)) / self.period
        return -self.k * mean_E

    def v1(self, t: ArrayLike, v1_0: float = 0.0) -> np.ndarray:
        """v1(t) = -(k/P(t)) t + v1_periodic(t): see :meth:`v1_periodic`."""
        t = np.asarray(t, dtype=float)
        return -self.k * t / self.P(t) + self.v1_periodic(t, v1_0)

    def v1_periodic(self, t: ArrayLike, v1_0: float = 0.0) -> np.ndarray:
        """The T-periodic part v1(t) + k t / P(t) = E(s) (v1_0 + Ib(s) - Ib(T) s / T)."""
        pm = self.period_map
        _, s = pm.split_time(t)
        return np.exp(pm.Ia(s)) * (v1_0 + pm.Ib(s) - pm.forcing_gain * s / self.period)

    # --- angular velocity ----------------------------------------------------------------
    def G1(self, t: ArrayLike) -> np.ndarray:
        """G1(t) = (omega(t + T) - omega(t)) / T = k sin(phi) / (S1 P) (T-periodic)."""
        t = np.asarray(t, dtype=float)
        phi = self.control.phi(t)
        g = kinematics.omega_rates(phi, 0.0, self.params.c1, self.params.c2)[0]
        return -self.k * g / self.P(t)

    def F1(self, t: ArrayLike, v1_0: float = 0.0) -> np.ndarray:
        """F1(t) = omega(t) - G1(t) t (T-periodic)."""
        t = np.asarray(t, dtype=float)
        return self.period_map.omega(t, v1_0) - self.G1(t) * t

    @property
    def mean_G1(self) -> float:
        """<G1>: the mean over a period of (omega(t + T) - omega(t)) / T = Ib(T) K1(T) / T^2."""
        pm = self.period_map
        return pm.forcing_gain * float(pm.K1(self.period)) / self.period**2

    @property
    def G1_scale(self) -> float:
        """The mean of ``|G1|`` over a period (the scale of the class test)."""
        pm = self.period_map
        s = np.linspace(0.0, self.period, 4096, endpoint=False)  # periodic: rectangle rule
        mean = float(np.mean(np.abs(pm.g(s) * np.exp(pm.Ia(s)))))
        return abs(pm.forcing_gain) * mean / self.period

    @property
    def omega_class(self) -> str:
        """"oscillating" (<G1> = 0 within the tolerance: zeros of omega spaced by T) or
        "growing" (the mean of omega over a period grows linearly)."""
        if abs(self.mean_G1) <= self.omega_tol * self.G1_scale:
            return "oscillating"
        return "growing"

    # --- heading ---------------------------------------------------------------------------
    def G2(self, t: ArrayLike, v1_0: float = 0.0) -> np.ndarray:
        """The T-periodic coefficient of t in psi(t) = 1/2 <G1> t^2 + G2 t + F2."""
        pm = self.period_map
        T = self.period
        _, s = pm.split_time(t)
        kappa, gamma, k2 = float(pm.K1(T)), pm.forcing_gain, float(pm.K2(T))
        return (v1_0 * kappa + k2 - 0.5 * kappa * gamma - kappa * gamma * s / T
                + gamma * pm.K1(s)) / T

    def F2(self, t: ArrayLike, v1_0: float = 0.0, psi_0: float = 0.0) -> np.ndarray:
        """The T-periodic remainder F2 of psi(t) = 1/2 <G1> t^2 + G2 t + F2."""
        pm = self.period_map
        T = self.period
        _, s = pm.split_time(t)
        kappa, gamma, k2 = float(pm.K1(T)), pm.forcing_gain, float(pm.K2(T))
        K1s = pm.K1(s)
        return (psi_0 - (s / T) * (v1_0 * kappa + k2 - 0.5 * kappa * gamma)
                + 0.5 * kappa * gamma * s**2 / T**2 - gamma * s * K1s / T
                + v1_0 * K1s + pm.K2(s))

    def psi(self, t: ArrayLike, v1_0: float = 0.0, psi_0: float = 0.0) -> np.ndarray:
        """psi(t) from the decomposition 1/2 <G1> t^2 + G2(t) t + F2(t)."""
        t = np.asarray(t, dtype=float)
        return (0.5 * self.mean_G1 * t**2 + self.G2(t, v1_0) * t
                + self.F2(t, v1_0, psi_0))


def frictionless(model: Model | ReducedParams, control: Control, *,
                 pm: PeriodMap | None = None,
                 omega_tol: float = OMEGA_CLASS_TOL) -> FrictionlessAnalysis:
    """Analyse the frictionless regime (k1 = k2 = 0) of a model under a periodic control.

    Raises:
        InvalidParameterError: the parameters have friction (use :func:`.viscous.viscous`).
        SingularControlError: the control is not admissible.
    """
    if isinstance(model, ReducedParams):
        model = Model(model)
    params = model.params
    if params.has_friction:
        raise InvalidParameterError(
            f"the frictionless analysis needs k1 = k2 = 0, got k1={params.k1!r}, "
            f"k2={params.k2!r} (use the viscous analysis)"
        )
    if pm is None:
        pm = period_map(model, control)
    T = pm.period

    def bp(t):
        c = model.coefficients(control.phi(t), control.dphi(t), control.ddphi(t))
        return c.B * P_closed_form(params, control, t)

    k = float(chebyshev_on_period(bp, T).integ(lbnd=0.0)(T)) / T
    return FrictionlessAnalysis(pm, k, omega_tol)
