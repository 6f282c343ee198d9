"""Gait primitives: the rigid motion of one period of a gait, and of a coast, in closed form.

Over one period of a periodic gait started at its phase 0 with the speed u (``v1``), the
racer's hinge P moves by F(u) in the frame turned by the heading at the period's start, the
heading advances by u K1(T) + K2(T) and the speed becomes E(T) (u + Ib(T)) -- the exact
one-period map of :mod:`rollerracer.model.period_map` (the module docstring of
:mod:`rollerracer.analysis.planar` derives it). :class:`GaitPrimitive` evaluates it for many
speeds at once, so a planner composes whole sequences of periods without integrating.

A hinge held still at the angle b (a :class:`~rollerracer.controls.Hold`, "coasting") has
phi' = phi'' = 0, so (2.6) reduces to v1' = -C(b) v1 and the heading rate to omega = g(b) v1
with g = -sin b / S1(b): the racer rolls on a circle of curvature -g (a straight line at b = 0)
while its speed decays as exp(-C t). With s = the distance rolled,

    s(t) = v (1 - exp(-C t)) / C,     psi = psi_0 + g s,
    z = z_0 + exp(i psi_0) (1 - i c1 g) (exp(i g s) - 1) / (i g)

(:func:`coast`). Both are exact solutions of the reduced model; the blends of a schedule
between gaits are not (a planner refines on the full model).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..controls import Harmonic
from ..errors import InvalidParameterError
from ..model import PeriodMap, kinematics
from ..model.model import Model
from ..model.period_map import period_map

__all__ = ["GaitPrimitive", "gait_primitive", "Coast", "coast", "coast_decay"]


@dataclass(frozen=True)
class GaitPrimitive:
    """The one-period map of the harmonic gait alpha sin(Omega t) + beta.

    Attributes
    ----------
    control : Harmonic
        The gait.
    period_map : PeriodMap
        Its spectral one-period solution (the source of every number here).
    """

    control: Harmonic
    period_map: PeriodMap

    @property
    def period(self) -> float:
        """T = 2 pi / Omega."""
        return float(self.period_map.period)

    def step(self, u: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One period started with the speed(s) u at phase 0.

        Parameters
        ----------
        u : array_like
            v1 at the period's start.

        Returns
        -------
        u_next, dpsi, d : ndarray
            the speed at the next period's start E(T) (u + Ib(T)), the heading change
            u K1(T) + K2(T), and the displacement F(u) of P (complex x + i y) in the frame of
            the heading at the period's start.
        """
        pm = self.period_map
        u = np.atleast_1d(np.asarray(u, dtype=float))
        T = pm.period
        u_next = pm.multiplier * (u + pm.forcing_gain)
        dpsi = u * float(pm.K1(T)) + float(pm.K2(T))
        return u_next, dpsi, pm.displacement(u)

    def advance(self, z: ArrayLike, psi: ArrayLike, u: ArrayLike, periods: int
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The poses (z, psi) and speeds u after ``periods`` whole periods (arrays broadcast).

        Returns the states after 1, 2, ..., ``periods`` periods stacked along a new first axis.
        """
        z, psi, u = (np.array(a, dtype=dt) for a, dt in ((z, complex), (psi, float), (u, float)))
        z, psi, u = np.broadcast_arrays(z, psi, u)
        out = []
        for _ in range(int(periods)):
            u_next, dpsi, d = self.step(u.ravel())
            z = z + np.exp(1j * psi) * d.reshape(u.shape)
            psi = psi + dpsi.reshape(u.shape)
            u = u_next.reshape(u.shape)
            out.append((z, psi, u))
        if not out:
            empty = np.zeros((0, *u.shape))
            return empty.astype(complex), empty, empty
        return tuple(np.stack(a) for a in zip(*out, strict=True))  # type: ignore[return-value]


def gait_primitive(model: Model, alpha: float, beta: float, Omega: float) -> GaitPrimitive:
    """The :class:`GaitPrimitive` of alpha sin(Omega t) + beta on ``model``.

    Raises
    ------
    SingularControlError
        The gait reaches S1 = 0 (from the period map's check of the control).
    """
    control = Harmonic(alpha=alpha, Omega=Omega, beta=beta)
    return GaitPrimitive(control, period_map(model, control))


def coast_decay(model: Model, angle: float) -> float:
    """C(b): the rate at which v1 decays while the hinge is held at ``angle`` (0 frictionless)."""
    zero = np.zeros(1)
    return float(model.coefficients(np.full(1, float(angle)), zero, zero).C[0])


@dataclass(frozen=True)
class Coast:
    """The motion of a coast from the pose (0, 0, 0) (see the module docstring).

    Attributes
    ----------
    speed : ndarray
        v1 at the end.
    rotation : ndarray
        The heading change g s.
    displacement : ndarray
        The displacement of P (complex), in the frame of the heading at the coast's start.
    distance : ndarray
        s, the integral of v1 over the coast.
    """

    speed: np.ndarray
    rotation: np.ndarray
    displacement: np.ndarray
    distance: np.ndarray


def coast(model: Model, angle: float, v: ArrayLike, duration: ArrayLike) -> Coast:
    """A coast of ``duration`` with the hinge held at ``angle``, started with the speed v.

    Exact for the reduced model (phi' = phi'' = 0). v and duration broadcast.
    """
    if not math.isfinite(angle):
        raise InvalidParameterError(f"angle must be finite, got {angle!r}")
    p = model.params
    v, tau = np.broadcast_arrays(np.asarray(v, dtype=float), np.asarray(duration, dtype=float))
    c = coast_decay(model, angle)
    g = float(kinematics.omega_rates(angle, 0.0, p.c1, p.c2)[0])
    decay = np.exp(-c * tau)
    # s = v (1 - e^{-c tau}) / c, continuous at c = 0 (-expm1(-x)/x -> 1)
    x = c * tau
    frac = np.where(x > 1e-12, -np.expm1(-x) / np.where(x > 1e-12, x, 1.0), 1.0 - 0.5 * x)
    s = v * tau * frac
    # (e^{i g s} - 1) / (i g) = s e^{i g s / 2} sinc(g s / 2 pi), exact at g = 0 too
    arc = s * np.exp(0.5j * g * s) * np.sinc(g * s / (2.0 * math.pi))
    return Coast(v * decay, g * s, (1.0 - 1j * p.c1 * g) * arc, s)
